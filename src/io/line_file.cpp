#include "sph/io/line_file.hpp"

#include <cerrno>
#include <stdexcept>
#include <system_error>

#include "sph/io/byte_codec.hpp"
#include "sph/io/files.hpp"

namespace sph {

void LineFile::start() {
    open(std::ios::trunc);
    length_ = 0;
}

void LineFile::append(std::string_view lines) {
    errno = 0;
    file_.write(lines.data(), static_cast<std::streamsize>(lines.size()));
    file_.flush();
    if (!file_) {
        // Part of the lines may have reached the disk (a full one takes what fits).
        const auto failure = write_failure(path_);
        file_.close();
        failed_ = true;
        std::error_code ignored;
        std::filesystem::resize_file(path_, length_, ignored);
        throw failure;
    }
    length_ += lines.size();
}

void LineFile::close() {
    file_.close();
    if (!file_) throw write_failure(path_);
}

std::string LineFile::saved() const {
    // Lines were lost: no restart could continue the file as if never stopped.
    if (failed_)
        throw std::runtime_error(path_.string() + ": lines were lost in a failed write; no checkpoint continues it");
    ByteWriter state;
    state.u64(length_);
    return state.take();
}

void LineFile::resume(const std::string& saved) {
    if (saved.empty()) {
        start();
        return;
    }
    ByteReader state(saved);
    const std::uint64_t length = state.u64();
    std::error_code error;
    const auto size = std::filesystem::file_size(path_, error);
    if (error || size < length) {
        throw std::runtime_error(path_.string() + ": shorter than when the checkpoint was written (" +
                                 std::to_string(length) + " bytes); cannot continue it");
    }
    std::filesystem::resize_file(path_, length);
    length_ = length;
    open(std::ios::app);
}

void LineFile::open(std::ios::openmode mode) {
    file_.open(path_, std::ios::out | mode);
    if (!file_) throw std::runtime_error(path_.string() + ": cannot be written");
}

}  // namespace sph
