#pragma once

#include <filesystem>

namespace sph {

/// Holds the output folder for one run: a second run into the same folder, from any process on
/// this machine, is refused while this object lives (an advisory lock on `<folder>/.sph-vis.lock`,
/// released by the kernel whenever the process ends, however it ends).
class OutputLock {
public:
    /// Takes the lock. Throws ConfigError naming the folder when another run holds it, and
    /// std::runtime_error when the lock file cannot be made.
    explicit OutputLock(const std::filesystem::path& folder);
    ~OutputLock();
    OutputLock(const OutputLock&) = delete;
    OutputLock& operator=(const OutputLock&) = delete;

private:
    int descriptor_ = -1;
};

}  // namespace sph
