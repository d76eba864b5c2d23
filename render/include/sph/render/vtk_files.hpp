#pragma once
// Files written by VTK writers, whole or not at all: written beside their name and renamed once
// whole (io/files.hpp), with VTK's own error printing silenced while they write, so that a
// failure (a full disk) is one line from sph-vis that names the file, not VTK's multi-line log.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "sph/io/files.hpp"

namespace sph::render {

/// Turns VTK's printing of errors and warnings off while it lives (on the one thread that uses
/// VTK): the callers check the writers' error codes themselves.
class QuietVtkMessages {
public:
    QuietVtkMessages();
    ~QuietVtkMessages();
    QuietVtkMessages(const QuietVtkMessages&) = delete;
    QuietVtkMessages& operator=(const QuietVtkMessages&) = delete;

private:
    bool was_on_;
};

/// What a VTK error code means for a user ("the disk is full"), for the one-line message.
std::string describe_vtk_write_error(unsigned long code);

/// Runs `writer` (its input already set) into `file` through its partial path. Throws
/// std::runtime_error naming the file.
template <typename Writer>
void write_whole(Writer& writer, const std::filesystem::path& file) {
    const auto partial = partial_path(file);
    writer.SetFileName(partial.c_str());
    bool written = true;
    {
        QuietVtkMessages quiet;
        if constexpr (std::is_same_v<decltype(writer.Write()), void>) {
            writer.Write();
        } else {
            written = writer.Write() == 1;
        }
    }
    const unsigned long code = writer.GetErrorCode();
    if (!written || code != 0) {
        std::error_code ignored;
        std::filesystem::remove(partial, ignored);
        throw std::runtime_error(file.string() + ": write failed" + describe_vtk_write_error(code));
    }
    publish(file);
}

}  // namespace sph::render
