#include "tools/ranks/ranks.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "planner/internal/plan_codec.hpp"
#include "tools/command_registry.hpp"
#include "tools/ranks/internal_backend.hpp"

namespace redmill::cli::ranks {
namespace {

planner::ProcessGroup* the_group = nullptr;
int launched_rank = 0;  // from the launcher's environment (a build without MPI)

// The launcher's rank and size: OpenMPI's mpirun (OMPI_COMM_WORLD_*) or a PMI launcher (MPICH's
// mpiexec, Slurm's srun with PMI). Size 1 without one.
std::pair<int, int> launcher_rank_and_size() {
  for (const auto& [rank_key, size_key] :
       {std::pair{"OMPI_COMM_WORLD_RANK", "OMPI_COMM_WORLD_SIZE"},
        std::pair{"PMI_RANK", "PMI_SIZE"}}) {
    const char* size_text = std::getenv(size_key);
    if (size_text == nullptr) continue;
    const char* rank_text = std::getenv(rank_key);
    return {rank_text != nullptr ? std::atoi(rank_text) : 0, std::max(1, std::atoi(size_text))};
  }
  return {0, 1};
}

// Ranks other than 0 print nothing: progress, notes, warnings and errors are rank 0's (a rank's
// own failure reaches rank 0 through check_point and finish).
void silence() {
  const int null = ::open("/dev/null", O_WRONLY);
  if (null < 0) return;
  std::fflush(stdout);
  std::fflush(stderr);
  ::dup2(null, STDOUT_FILENO);
  ::dup2(null, STDERR_FILENO);
  ::close(null);
}

bool shares_work(std::string_view command) {
  return command == "optimize" || command == "placement";
}

struct Outcome {
  int exit_code = 0;
  std::string message;
};

// Every rank's outcome to rank 0, which picks the run's (its own failure first, else the lowest
// failing rank's), and back to every rank.
Outcome agree(const Outcome& local) {
  if (the_group == nullptr) return local;
  planner::ByteWriter out;
  out.put(local.exit_code);
  out.put(local.message);
  auto parts = the_group->gather_to_root(out.take());
  std::string verdict;
  if (!parts) {
    verdict = "2\n" + parts.error().message;
  } else if (the_group->root()) {
    Outcome chosen = local;
    for (int r = 1; r < size() && chosen.exit_code == 0; ++r) {
      planner::ByteReader in((*parts)[static_cast<std::size_t>(r)]);
      Outcome other;
      in.get(other.exit_code);
      in.get(other.message);
      if (other.exit_code != 0)
        chosen = {other.exit_code, "rank " + std::to_string(r) + ": " + other.message};
    }
    verdict = std::to_string(chosen.exit_code) + "\n" + chosen.message;
  }
  if (auto ok = the_group->broadcast_from_root(verdict); !ok) return {2, ok.error().message};
  const auto newline = verdict.find('\n');
  return {std::atoi(verdict.substr(0, newline).c_str()), verdict.substr(newline + 1)};
}

Outcome outcome_of(const std::exception_ptr& error) {
  if (!error) return {};
  try {
    std::rethrow_exception(error);
  } catch (const CommandError& e) {
    return {e.exit_code, e.what()};
  } catch (const std::exception& e) {
    return {1, e.what()};
  } catch (...) {
    return {1, "unknown error"};
  }
}

}  // namespace

std::optional<std::string> start(int& argc, char**& argv) {
  const auto [rank, launched_size] = launcher_rank_and_size();
  if (launched_size <= 1) return std::nullopt;
  launched_rank = rank;
  if (!backend::built()) {
    if (rank != 0) silence();
    return "started as " + std::to_string(launched_size) +
           " processes by an MPI launcher, but this redmill was built without MPI support "
           "(redmill --version; configure with -DREDMILL_MPI=ON and an MPI library, Debian: "
           "libopenmpi-dev); run it without mpirun";
  }
  the_group = backend::start(argc, argv);
  if (the_group->rank() != 0) silence();
  const std::string_view command = argc > 1 ? argv[1] : "";
  if (!command.empty() && command.front() != '-' && !shares_work(command)) {
    return "redmill " + std::string(command) +
           " runs as one process; only optimize and placement " +
           "share their work among MPI ranks (started as " + std::to_string(size()) +
           " ranks): run it without mpirun";
  }
  return std::nullopt;
}

int rank() { return the_group != nullptr ? the_group->rank() : launched_rank; }
int size() { return the_group != nullptr ? the_group->size() : 1; }
planner::ProcessGroup* group() { return the_group; }

std::string version_text() {
  return backend::built() ? "MPI: " + backend::library_version() : std::string("MPI: not built");
}

void check_point(const std::exception_ptr& local) {
  const Outcome agreed = agree(outcome_of(local));
  if (agreed.exit_code == 0) return;
  if (local) std::rethrow_exception(local);
  throw CommandError(agreed.message, agreed.exit_code);
}

int finish(int exit_code, const std::string& message) {
  const Outcome agreed = agree({exit_code, message});
  if (!agreed.message.empty()) {
    std::fprintf(stderr, "redmill: %s\n", agreed.message.c_str());
    std::fflush(stderr);
  }
  backend::end();
  the_group = nullptr;
  return agreed.exit_code;
}

}  // namespace redmill::cli::ranks
