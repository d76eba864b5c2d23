#pragma once
// The world communicator of a run. Only src/parallel/mpi_comm.cpp includes mpi.h; a build without
// MPI (-DSPH_WITH_MPI=OFF) links src/parallel/serial_world.cpp instead.

#include <memory>
#include <string>

#include "sph/parallel/comm.hpp"

namespace sph {

/// An MPI communicator over all ranks when the program was started by an MPI launcher (mpirun,
/// mpiexec, srun), and a SerialComm otherwise, so that a plain run pays no MPI start-up.
/// MPI is finalised when the returned object is destroyed. A build without MPI refuses to run as
/// one of several processes (std::runtime_error): each would write the same files.
std::unique_ptr<Comm> make_world_comm(int& argc, char**& argv);

/// The MPI library this build runs with, in a few words ("Open MPI v4.1.4, ..."), or that it has
/// none. Needs no MPI_Init.
std::string mpi_library();

/// Whether an MPI launcher started this process: launchers set variables in every process they
/// start (Open MPI, PMIx, MPICH/Hydra, Slurm).
bool started_by_launcher();
/// How many processes the launcher started, as far as its variables say (1 when they do not).
int launcher_world_size();

}  // namespace sph
