#pragma once
// Runs a program as a user does, in a folder, and captures what it says: the one process runner
// of the tests (the `redmill` CLI, mpiexec, h5dump, the example scripts).
#include <filesystem>
#include <string>
#include <vector>

namespace redmill::testing {

struct ProgramRun {
  int exit_code = -1;      // its exit status; 128 + N when signal N ended it (as a shell says)
  int signal = 0;          // the signal that ended it, 0 when it exited
  bool timed_out = false;  // still running after the timeout, so killed with SIGKILL
  std::string out, err;    // what it wrote on stdout and stderr
};

struct RunSettings {
  std::vector<std::string> env;  // "NAME=value": set, in place of an inherited NAME
  double timeout_s = 0.0;        // > 0: a run still going after that long is killed
};

// `program args...` (a path, or a name looked up in PATH) with the working directory `dir`. stdout
// and stderr go to files in `dir` (.cli_stdout, .cli_stderr), read and removed when it ends.
ProgramRun run_program(const std::filesystem::path& dir, const std::string& program,
                       const std::vector<std::string>& args, const RunSettings& settings = {});

// "exit 2, signal 0\nstdout: ...\nstderr: ..." for assertion messages.
std::string describe(const ProgramRun& run);

#ifdef REDMILL_EXE
// `redmill args...` (the built executable of the test target) in `dir`.
inline ProgramRun run_redmill(const std::filesystem::path& dir,
                              const std::vector<std::string>& args,
                              const RunSettings& settings = {}) {
  return run_program(dir, REDMILL_EXE, args, settings);
}
#endif

}  // namespace redmill::testing
