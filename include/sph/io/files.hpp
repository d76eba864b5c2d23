#pragma once
// Files that are never seen half-written: each is written beside its name and renamed into place
// once whole, so a run that is killed leaves the previous version or the new one, never a part.

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace sph {

/// Where a file is written before it is whole: `file` with ".partial" appended.
std::filesystem::path partial_path(const std::filesystem::path& file);

/// Renames `partial_path(file)` to `file` (atomic within a folder). Throws std::runtime_error.
void publish(const std::filesystem::path& file);

/// The error of a write to `file` that just failed: "FILE: write failed: REASON", the reason from
/// errno (for example "No space left on device") when the failure set it.
std::runtime_error write_failure(const std::filesystem::path& file);

/// Writes `text` to `file` through its partial path. Throws std::runtime_error naming the file.
void write_atomically(const std::filesystem::path& file, std::string_view text);
/// The same for a text in pieces, one after the other (written by several threads, never joined).
void write_atomically(const std::filesystem::path& file, const std::vector<std::string>& pieces);

}  // namespace sph
