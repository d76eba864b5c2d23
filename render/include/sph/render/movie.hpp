#pragma once
// movie.mp4 from a run's frames, through ffmpeg: the command the user is shown and the one
// --movie runs are the same.

#include <filesystem>
#include <string>

namespace sph::render {

/// The ffmpeg command line that assembles `output_dir`/frames into `output_dir`/movie.mp4, each
/// word shell-quoted, to be pasted.
std::string movie_command(const std::filesystem::path& output_dir);

/// Runs that command (found on the PATH) and waits for it. A stop signal that arrives meanwhile
/// is passed on to ffmpeg. Throws std::runtime_error ("--movie: ...") when ffmpeg is missing,
/// fails or was stopped; no movie.mp4 is left then.
void make_movie(const std::filesystem::path& output_dir);

}  // namespace sph::render
