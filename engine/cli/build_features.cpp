// The optional parts of this build, for `relmc --version`.
#include "commands.hpp"

#if RELMC_HAVE_MPI
#include "relmc/mpi/mpi_runner.hpp"
#endif

namespace relmc::cli {

std::string build_features()
{
#if RELMC_HAVE_MPI
    return "MPI: built in, " + mpi::library_description() + " (mpirun -np N relmc run STUDY; docs/cluster.md)";
#else
    return "MPI: not built in (relmc run uses one process; --shard K/N and relmc merge work without MPI)";
#endif
}

} // namespace relmc::cli
