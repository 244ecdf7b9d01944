// A build without MPI: every process is alone.
#include "tools/ranks/internal_backend.hpp"

namespace redmill::cli::ranks::backend {

bool built() { return false; }
std::string library_version() { return ""; }
planner::ProcessGroup* start(int&, char**&) { return nullptr; }
void end() {}

}  // namespace redmill::cli::ranks::backend
