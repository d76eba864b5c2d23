#include "sph/render/movie.hpp"

#include <algorithm>
#include <fcntl.h>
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
    return {"-framerate",
            "30",
            "-i",
            frames + "/frame_%06d.png",
            "-vf",
            "pad=ceil(iw/2)*2:ceil(ih/2)*2",
            "-pix_fmt",
            "yuv420p",
            (output_dir / "movie.mp4").string()};
}

pid_t spawn(const std::vector<std::string>& args, const posix_spawn_file_actions_t* actions = nullptr) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    pid_t child = 0;
    if (posix_spawnp(&child, argv[0], actions, nullptr, argv.data(), environ) != 0) return -1;
    return child;
}

// Waits for `child`; its exit code, or -1 when it did not exit. A stop signal that arrives
// meanwhile (stop_signals.hpp) is passed on, so that ffmpeg does not outlive the run.
int wait_for(pid_t child) {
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

// Runs `args` (found on the PATH) and waits for it; its exit code, or -1 when it could not start
// or did not exit. posix_spawnp: nothing runs in the child between fork and exec.
int run_program(const std::vector<std::string>& args) {
    const pid_t child = spawn(args);
    return child < 0 ? -1 : wait_for(child);
}

void need_ffmpeg() {
    if (find_program("ffmpeg").empty()) {
        throw std::runtime_error("--movie: ffmpeg is not on the PATH (install the ffmpeg package)");
    }
}

std::runtime_error ffmpeg_failed(int status) {
    if (stop_signal() != 0) return std::runtime_error("--movie: stopped by a signal; no movie.mp4");
    return std::runtime_error("--movie: ffmpeg failed with exit code " + std::to_string(status));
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
    need_ffmpeg();
    std::vector<std::string> command = {"ffmpeg", "-y", "-v", "error"};
    const std::vector<std::string> movie = movie_arguments(output_dir);
    command.insert(command.end(), movie.begin(), movie.end());
    const int status = run_program(command);
    if (status != 0) {
        std::error_code ignored;
        fs::remove(output_dir / "movie.mp4", ignored);  // a movie cut short is no movie
        throw ffmpeg_failed(status);
    }
}

MovieStream::MovieStream(const fs::path& output_dir, int width, int height)
    : movie_(output_dir / "movie.mp4"), partial_(output_dir / "movie.mp4.partial") {
    need_ffmpeg();
    // A reader that goes away must make write() fail, not end the process.
    ::signal(SIGPIPE, SIG_IGN);
    int ends[2];
    if (pipe2(ends, O_CLOEXEC) != 0) throw std::runtime_error("--movie: no pipe to ffmpeg");
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, ends[0], STDIN_FILENO);  // dup2 clears close-on-exec
    const std::string size = std::to_string(width) + "x" + std::to_string(height);
    child_ = spawn({"ffmpeg",
                    "-y",
                    "-v",
                    "error",
                    "-f",
                    "rawvideo",
                    "-pix_fmt",
                    "rgb24",
                    "-s",
                    size,
                    "-framerate",
                    "30",
                    "-i",
                    "-",
                    "-vf",
                    "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                    "-pix_fmt",
                    "yuv420p",
                    "-f",
                    "mp4",
                    partial_.string()},
                   &actions);
    posix_spawn_file_actions_destroy(&actions);
    close(ends[0]);
    if (child_ < 0) {
        close(ends[1]);
        throw std::runtime_error("--movie: ffmpeg could not be started");
    }
    input_ = ends[1];
}

MovieStream::~MovieStream() {
    if (child_ <= 0) return;
    // Not finished (the run stopped or failed): a movie of part of a run is no movie.
    close(input_);
    input_ = -1;
    kill(child_, SIGTERM);
    int status = 0;
    waitpid(child_, &status, 0);
    std::error_code ignored;
    fs::remove(partial_, ignored);
}

void MovieStream::add(const RgbImage& frame) {
    const auto row_bytes = 3 * static_cast<std::size_t>(frame.width());
    rgb_.resize(row_bytes * frame.height());
    for (int y = 0; y < frame.height(); ++y) std::copy_n(frame.row(y), row_bytes, rgb_.data() + y * row_bytes);
    const auto* bytes = rgb_.data();
    std::size_t left = rgb_.size();
    while (left > 0) {
        const ssize_t written = write(input_, bytes, left);
        if (written < 0 && errno == EINTR) continue;
        if (written <= 0) throw std::runtime_error("--movie: ffmpeg stopped taking frames");
        bytes += written;
        left -= static_cast<std::size_t>(written);
    }
}

void MovieStream::finish() {
    if (child_ <= 0) return;  // finished already (observers may finish twice after a failure)
    close(input_);            // the end of the movie
    input_ = -1;
    const int status = wait_for(child_);
    child_ = 0;
    std::error_code ignored;
    if (status != 0) {
        fs::remove(partial_, ignored);
        throw ffmpeg_failed(status);
    }
    fs::rename(partial_, movie_);
}

}  // namespace sph::render
