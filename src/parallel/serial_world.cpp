// The world of a build without MPI (-DSPH_WITH_MPI=OFF): one rank.

#include <stdexcept>
#include <string>

#include "sph/parallel/mpi_comm.hpp"

namespace sph {

std::string mpi_library() {
    return "no MPI (built without it: one process)";
}

std::unique_ptr<Comm> make_world_comm(int&, char**&) {
    if (started_by_launcher() && launcher_world_size() > 1) {
        throw std::runtime_error("this build has no MPI (cmake -DSPH_WITH_MPI=ON builds it with MPI): it runs as " +
                                 std::to_string(launcher_world_size()) +
                                 " separate processes that would write the same files; run it without mpirun");
    }
    return std::make_unique<SerialComm>();
}

}  // namespace sph
