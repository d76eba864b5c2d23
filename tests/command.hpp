#pragma once
// Runs a command line as a user would type it, capturing stdout, stderr and the exit code, in a
// temporary folder that each test gets for itself. Test code only.

#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "sph/io/text.hpp"

namespace sph::testing {

struct Result {
    int exit_code;
    std::string out, err;
};

inline std::string read_file(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The command that starts `ranks` processes of `program` under `mpiexec`, as the tests start
/// them: as root Open MPI wants both variables; on two cores more than two ranks need
/// oversubscribing; and HWLOC_COMPONENTS=-gl keeps mpirun's hwloc from opening the X displays :0
/// to :9 (its GL plugin looks for NVIDIA GPUs there), where another process's X server may go
/// away under it and end the whole job with "X connection to :0 broken".
inline std::string under_mpirun(const std::string& mpiexec, int ranks, const std::string& program) {
    return "env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 HWLOC_COMPONENTS=-gl " + mpiexec +
           " --oversubscribe -np " + std::to_string(ranks) + " " + program;
}

/// A shell script that starts `command` in the background, sends it SIGTERM 0.2 s after `file`
/// first holds something (at most 30 s later), waits for it and prints "exit=CODE" on stderr.
inline std::string sigterm_once_written(const std::string& command, const std::filesystem::path& file) {
    const std::string written = "[ -s " + shell_quoted(file.string()) + " ]";
    return command + " & run=$!; i=0; until " + written +
           " || [ $i -ge 600 ]; do sleep 0.05; i=$((i+1)); done; sleep 0.2; kill -TERM $run; wait $run; "
           "echo exit=$? >&2";
}

/// A file system of `bytes` (a tmpfs) at `where` while this object lives, to fill up in a test.
/// mounted() is false where this process may not mount one (not root, or a container without
/// the capability); error() then says why.
class SmallFilesystem {
public:
    SmallFilesystem(const std::filesystem::path& where, std::size_t bytes) : where_(where) {
        std::filesystem::create_directories(where);
        const std::string options = "size=" + std::to_string(bytes);
        if (::mount("tmpfs", where.c_str(), "tmpfs", MS_NOSUID | MS_NODEV, options.c_str()) == 0) {
            mounted_ = true;
        } else {
            error_ = std::strerror(errno);
        }
    }
    ~SmallFilesystem() {
        if (mounted_) ::umount2(where_.c_str(), MNT_DETACH);
    }
    SmallFilesystem(const SmallFilesystem&) = delete;
    SmallFilesystem& operator=(const SmallFilesystem&) = delete;
    bool mounted() const { return mounted_; }
    const std::string& error() const { return error_; }

private:
    std::filesystem::path where_;
    bool mounted_ = false;
    std::string error_;
};

/// A fixture with a fresh folder `dir_` and `run(args)` for commands.
class CommandTest : public ::testing::Test {
protected:
    void SetUp() override {
        // A parameterised test's name ("Name/0") holds a slash: one folder, not a folder in a
        // folder that would stay behind.
        std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
        std::replace(name.begin(), name.end(), '/', '-');
        dir_ = std::filesystem::temp_directory_path() / ("sph-test-" + std::to_string(::getpid()) + "-" + name);
        std::filesystem::remove_all(dir_);
        std::filesystem::create_directories(dir_);
    }
    // A failed test leaves its folder, named in the log, for a look at what its commands wrote.
    void TearDown() override {
        if (HasFailure()) {
            std::fprintf(stderr, "kept the failed test's folder %s\n", dir_.c_str());
            return;
        }
        std::filesystem::remove_all(dir_);
    }

    /// Runs `program args...` with no standard input; `program` may hold words of its own.
    Result run(const std::string& program, const std::vector<std::string>& args) const {
        // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on " " + string.
        std::string command = program;
        for (const auto& a : args) {
            command += ' ';
            command += shell_quoted(a);
        }
        command += " >";
        command += shell_quoted((dir_ / "stdout").string());
        command += " 2>";
        command += shell_quoted((dir_ / "stderr").string());
        command += " </dev/null";
        const int status = std::system(command.c_str());
        return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_file(dir_ / "stdout"), read_file(dir_ / "stderr")};
    }

    std::filesystem::path dir_;
};

#ifdef SPH_VIS_EXECUTABLE
/// A CommandTest whose run(args) runs sph-vis.
class VisCommandTest : public CommandTest {
protected:
    using CommandTest::run;
    Result run(const std::vector<std::string>& args) const { return CommandTest::run(SPH_VIS_EXECUTABLE, args); }
};
#endif

}  // namespace sph::testing
