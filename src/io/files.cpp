#include "sph/io/files.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <stdexcept>
#include <system_error>

namespace sph {

std::filesystem::path partial_path(const std::filesystem::path& file) {
    return std::filesystem::path(file.string() + ".partial");
}

void publish(const std::filesystem::path& file) {
    std::error_code error;
    std::filesystem::rename(partial_path(file), file, error);
    if (error) throw std::runtime_error(file.string() + ": " + error.message());
}

std::runtime_error write_failure(const std::filesystem::path& file) {
    const int error = errno;
    return std::runtime_error(file.string() + ": write failed" + (error != 0 ? ": " + std::string(std::strerror(error)) : ""));
}

namespace {

template <typename Pieces>
void write_pieces_atomically(const std::filesystem::path& file, const Pieces& pieces) {
    const auto partial = partial_path(file);
    {
        errno = 0;
        std::ofstream out(partial, std::ios::out | std::ios::trunc | std::ios::binary);
        for (std::string_view piece : pieces) out.write(piece.data(), static_cast<std::streamsize>(piece.size()));
        out.close();
        if (!out) {
            const auto failure = write_failure(file);
            std::error_code ignored;
            std::filesystem::remove(partial, ignored);
            throw failure;
        }
    }
    publish(file);
}

}  // namespace

void write_atomically(const std::filesystem::path& file, std::string_view text) {
    write_pieces_atomically(file, std::initializer_list<std::string_view>{text});
}

void write_atomically(const std::filesystem::path& file, const std::vector<std::string>& pieces) {
    write_pieces_atomically(file, pieces);
}

}  // namespace sph
