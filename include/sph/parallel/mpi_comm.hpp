#pragma once
// The world communicator of a run. Only src/mpi_comm.cpp includes mpi.h.

#include <memory>

#include "sph/parallel/comm.hpp"

namespace sph {

/// An MPI communicator over all ranks when the program was started by an MPI launcher (mpirun,
/// mpiexec, srun), and a SerialComm otherwise, so that a plain run pays no MPI start-up.
/// MPI is finalised when the returned object is destroyed.
std::unique_ptr<Comm> make_world_comm(int& argc, char**& argv);

}  // namespace sph
