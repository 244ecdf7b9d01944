#pragma once
// The transport under tools/ranks/ranks.cpp: MPI (mpi_backend.cpp) or a single process
// (single_backend.cpp), chosen by REDMILL_MPI at configure time.
#include <string>

#include "planner/process_group.hpp"

namespace redmill::cli::ranks::backend {

bool built();
std::string library_version();  // first line of MPI_Get_library_version; "" without MPI
// Starts MPI (an MPI build under a launcher); returns the group of every rank.
planner::ProcessGroup* start(int& argc, char**& argv);
void end();  // MPI_Finalize, once, when started

}  // namespace redmill::cli::ranks::backend
