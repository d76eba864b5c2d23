#include "sph/render/movie.hpp"

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "sph/io/stop_signals.hpp"
#include "sph/io/text.hpp"
#include "sph/render/headless_display.hpp"

namespace sph::render {
namespace {

namespace fs = std::filesystem;

// ffmpeg's arguments that assemble the frames into movie.mp4. yuv420p needs even sizes: odd ones
// are padded. ffmpeg reads every % of the pattern as its own, so the folder's are doubled.
std::vector<std::string> movie_arguments(const fs::path& output_dir) {
    std::string frames;
    for (const char c : (output_dir / "frames").string()) frames += c == '%' ? std::string("%%") : std::string(1, c);
    return {"-framerate", "30", "-i", frames + "/frame_%06d.png", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2",
            "-pix_fmt", "yuv420p", (output_dir / "movie.mp4").string()};
}

// Runs `args` (found on the PATH) and waits for it; its exit code, or -1 when it could not start
// or did not exit. posix_spawnp: nothing runs in the child between fork and exec. A stop signal
// that arrives meanwhile (stop_signals.hpp) is passed on, so that ffmpeg does not outlive the run.
int run_program(const std::vector<std::string>& args) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    pid_t child = 0;
    if (posix_spawnp(&child, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
    bool passed_on = false;
    int status = 0;
    while (true) {
        const pid_t done = waitpid(child, &status, WNOHANG);
        if (done == child) break;
        if (done < 0 && errno != EINTR) return -1;
        if (!passed_on && stop_signal() != 0) {
            kill(child, SIGTERM);
            passed_on = true;
        }
        usleep(20000);
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

std::string movie_command(const fs::path& output_dir) {
    std::string command = "ffmpeg";
    for (const std::string& argument : movie_arguments(output_dir)) {
        command += ' ';  // in two steps: GCC 12 warns falsely (-Wrestrict) on " " + string
        command += shell_quoted(argument);
    }
    return command;
}

void make_movie(const fs::path& output_dir) {
    if (find_program("ffmpeg").empty()) {
        throw std::runtime_error("--movie: ffmpeg is not on the PATH (install the ffmpeg package)");
    }
    std::vector<std::string> command = {"ffmpeg", "-y", "-v", "error"};
    const std::vector<std::string> movie = movie_arguments(output_dir);
    command.insert(command.end(), movie.begin(), movie.end());
    const int status = run_program(command);
    if (status != 0) {
        std::error_code ignored;
        fs::remove(output_dir / "movie.mp4", ignored);  // a movie cut short is no movie
        if (stop_signal() != 0) throw std::runtime_error("--movie: stopped by a signal; no movie.mp4");
        throw std::runtime_error("--movie: ffmpeg failed with exit code " + std::to_string(status));
    }
}

}  // namespace sph::render
