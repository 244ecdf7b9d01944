#pragma once
// The MPI ranks of a `redmill` run (docs/mpi.md): `mpirun -np N redmill optimize|placement ...`
// shares the planner's work among N processes (planner/process_group.hpp); rank 0 prints and
// writes, the others are silent. MPI lives only here (and only in a build with REDMILL_MPI).
//
// A process is part of a run over ranks when an MPI launcher started it (its environment has
// OMPI_COMM_WORLD_SIZE or PMI_SIZE). Without a launcher MPI is not started at all (a single
// process, no MPI start-up cost).
#include <exception>
#include <optional>
#include <string>
#include <utility>

#include "planner/process_group.hpp"

namespace redmill::cli::ranks {

// First thing in main, before the command line is parsed. Started by a launcher with more than one
// process: an MPI build starts MPI and silences the standard output and error of every rank but
// 0; a build without MPI refuses. A command that does not share its work (anything but optimize
// and placement) is refused too. Returns the one-line error of a refusal.
std::optional<std::string> start(int& argc, char**& argv);

// 0 and 1 for a single process.
int rank();
int size();
// The ranks as the planner's process group; null for a single process.
planner::ProcessGroup* group();

// "MPI: <library version>" in an MPI build, "MPI: not built" otherwise (for --version).
std::string version_text();

// A collective check point: `local` is this rank's error (null when none). When a rank failed,
// every rank throws: its own error, or a CommandError with the exit code and message of the
// lowest failing rank ("rank N: ..."), so that no rank waits for another in the planner.
void check_point(const std::exception_ptr& local);

template <class F>
auto agreed(F&& work) -> decltype(work()) {
  std::optional<decltype(work())> value;
  std::exception_ptr error;
  try {
    value.emplace(work());
  } catch (...) {
    error = std::current_exception();
  }
  check_point(error);
  return std::move(*value);
}

// The end of a run, collective: every rank passes its exit code and error message; every rank
// returns the same exit code (rank 0's when it failed, else the lowest failing rank's), and the
// agreed message is printed ("redmill: ...", one line on stderr; only rank 0's stderr is open)
// before MPI ends here. Printing before MPI_Finalize matters: once a rank has finalized and
// exited non-zero, the launcher may kill rank 0 before a later print.
int finish(int exit_code, const std::string& message);

}  // namespace redmill::cli::ranks
