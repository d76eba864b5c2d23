#pragma once
// A file that grows by whole lines (energy.txt, excluded.txt): an append reaches the disk whole
// or not at all (a write that fails part-way, on a full disk, is cut back to the last whole
// line), and a run continued from a checkpoint cuts the file back to the length it had then.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace sph {

class LineFile {
public:
    explicit LineFile(std::filesystem::path path) : path_(std::move(path)) {}

    /// A fresh, empty file. Throws std::runtime_error naming it.
    void start();
    /// Writes and flushes whole lines; throws write_failure (files.hpp) after cutting back.
    void append(std::string_view lines);
    /// Closes; throws when the last bytes could not be written.
    void close();

    bool is_open() const { return file_.is_open(); }
    /// Whether an append failed: the run is then about to stop, and nothing more is written.
    bool failed() const { return failed_; }

    /// What a checkpoint keeps: the file's length. Throws std::runtime_error after a failed write.
    std::string saved() const;
    /// Continues from `saved` (a saved() of the run that wrote the checkpoint): the lines written
    /// after it are dropped and appends follow. Empty: that run kept no such file, a fresh one.
    /// Throws std::runtime_error when the file is shorter than it was then.
    void resume(const std::string& saved);

private:
    void open(std::ios::openmode mode);

    std::filesystem::path path_;
    std::ofstream file_;
    std::uint64_t length_ = 0;
    bool failed_ = false;
};

}  // namespace sph
