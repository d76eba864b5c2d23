#pragma once
// What the MPI test program's files share: the communicator of the ranks it was started on (set
// by its main), scenes by name, and a double's bits.

#include <bit>
#include <cstdint>
#include <string>
#include <vector>

#include "sph/io/run_config.hpp"
#include "sph/parallel/comm.hpp"

namespace sph {

extern Comm* world;

inline Scene scene(const std::string& name, std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"--case", name};
    args.insert(args.end(), extra.begin(), extra.end());
    return load_run_config(args).scene;
}

inline std::uint64_t bits(double value) { return std::bit_cast<std::uint64_t>(value); }

}  // namespace sph
