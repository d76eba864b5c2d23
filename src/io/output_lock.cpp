#include "sph/io/output_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "sph/io/config_error.hpp"

namespace sph {

OutputLock::OutputLock(const std::filesystem::path& folder) {
    const auto file = folder / ".sph-vis.lock";
    descriptor_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (descriptor_ < 0) throw std::runtime_error(file.string() + ": " + std::strerror(errno));
    if (::flock(descriptor_, LOCK_EX | LOCK_NB) != 0) {
        const int error = errno;
        ::close(descriptor_);
        descriptor_ = -1;
        if (error == EWOULDBLOCK) {
            throw ConfigError(folder.string() + ": another sph-vis run is writing there; wait for it or pass --output");
        }
        throw std::runtime_error(file.string() + ": " + std::strerror(error));
    }
}

OutputLock::~OutputLock() {
    if (descriptor_ >= 0) ::close(descriptor_);
}

}  // namespace sph
