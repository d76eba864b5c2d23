#pragma once
// Checkpoints: a run's whole state on disk, to continue it later on any number of ranks. The
// format is this project's own, portable between machines (byte_codec.hpp):
//
//   "sph-vis checkpoint\n"  magic, 19 bytes
//   u32  version            checkpoint_version; another is refused
//   u64  payload length
//   ...  payload            the scene's fingerprint, the state (Simulation::whole_state), and
//                           what each observer needs to continue, by name
//   u32  CRC-32 of everything before it
//
// A file that is cut short, corrupt, of another version or of another scene is refused with one
// line naming it.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "sph/data/scene.hpp"
#include "sph/run/observer.hpp"  // NamedValues
#include "sph/run/snapshot.hpp"

namespace sph {

constexpr std::uint32_t checkpoint_version = 2;  // 2: the density offsets of continuity density

struct Checkpoint {
    /// The scene as resolved, key by key (scene_fingerprint).
    NamedValues scene;
    /// Simulation::whole_state() of the run.
    Snapshot state;
    /// What each observer needs to continue (rank 0's), by observer name.
    NamedValues observers;
};

/// The keys of `scene` that make a run what it is, with their values: every physical and
/// numerical setting and the particles. Not T (a restart may extend a run), the name, nor what
/// is written and how it looks.
NamedValues scene_fingerprint(const Scene& scene);

/// Where a run in `output_dir` keeps its checkpoint.
std::filesystem::path checkpoint_file(const std::filesystem::path& output_dir);
/// The output folder of the run whose checkpoint `path` names (as read_checkpoint takes it).
std::filesystem::path output_folder_of_checkpoint(const std::filesystem::path& path);

std::string encode_checkpoint(const Checkpoint& checkpoint);
/// Throws std::runtime_error saying what is wrong with the bytes (no file name).
Checkpoint decode_checkpoint(std::string_view bytes);

/// Writes the checkpoint beside its name and renames it into place: the one before stays whole
/// until the new one is. Throws std::runtime_error naming the file.
void write_checkpoint(const std::filesystem::path& file, const Checkpoint& checkpoint);

/// Reads the checkpoint at `path`: a checkpoint file, a checkpoint/ folder or the output folder
/// of a run. Throws ConfigError, one line naming the file, when there is none or it cannot be
/// used; `file` gets the checkpoint file's path.
Checkpoint read_checkpoint(const std::filesystem::path& path, std::filesystem::path* file = nullptr);

/// Nothing when `scene` is the scene `checkpoint` was written for; else which key differs, as
/// "KEY is A there, B here".
std::string scene_difference(const Checkpoint& checkpoint, const Scene& scene);

}  // namespace sph
