#pragma once
// movie.mp4 from a run's frames, through ffmpeg: the command the user is shown and the one
// --movie runs on the PNG frames are the same; without PNG frames, the frames stream into
// ffmpeg's standard input as they are rendered.

#include <filesystem>
#include <string>
#include <vector>

#include <sys/types.h>

#include "sph/render/png_file.hpp"

namespace sph::render {

/// The ffmpeg command line that assembles `output_dir`/frames into `output_dir`/movie.mp4, each
/// word shell-quoted, to be pasted.
std::string movie_command(const std::filesystem::path& output_dir);

/// Runs that command (found on the PATH) and waits for it. A stop signal that arrives meanwhile
/// is passed on to ffmpeg. Throws std::runtime_error ("--movie: ...") when ffmpeg is missing,
/// fails or was stopped; no movie.mp4 is left then.
void make_movie(const std::filesystem::path& output_dir);

/// ffmpeg taking raw RGB frames on its standard input as they are rendered, into
/// `output_dir`/movie.mp4 (written beside it until finish()). Throws std::runtime_error
/// ("--movie: ...") when ffmpeg is missing or cannot be started.
class MovieStream {
public:
    MovieStream(const std::filesystem::path& output_dir, int width, int height);
    /// Unfinished (the run stopped or failed): stops ffmpeg and leaves no movie.
    ~MovieStream();
    MovieStream(const MovieStream&) = delete;
    MovieStream& operator=(const MovieStream&) = delete;

    /// The next frame, of the size given at the start. Throws when ffmpeg stopped taking them.
    void add(const RgbImage& frame);
    /// Ends the movie and waits for ffmpeg (a stop signal meanwhile is passed on); throws, with
    /// no movie left, when it failed.
    void finish();

private:
    std::filesystem::path movie_, partial_;
    pid_t child_ = 0;
    int input_ = -1;
    std::vector<std::uint8_t> rgb_;  // the frame as ffmpeg takes it (rows without filter bytes), reused
};

}  // namespace sph::render
