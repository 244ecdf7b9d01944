#pragma once
// Runs the built `redmill` as a user does (optionally under strace fault injection) and checks
// the catalogue's promises on the outcome.
#include <filesystem>
#include <string>
#include <vector>

#include "tests/support/program_run.hpp"
#include "tests/support/test_support.hpp"

namespace redmill::reliability {

using testing::describe;
using testing::ProgramRun;
using testing::slurp;
using testing::write_file;

// `redmill args...` in `dir`; with `strace_options` non-empty, under `strace -f <options>` (with
// `-o /dev/null` unless the options name an output). With timeout_s > 0 a run still going after
// that long is killed (SIGKILL) and reported as timed_out. A signal that ended the traced
// `redmill` is its `signal`, as if it ran alone.
ProgramRun run_redmill(const std::filesystem::path& dir, const std::vector<std::string>& args,
                       const std::vector<std::string>& strace_options = {}, double timeout_s = 0.0);

bool have_strace();

// Files and folders below `dir` whose name holds ".tmp.".
std::vector<std::filesystem::path> temporaries_in(const std::filesystem::path& dir);

// The stderr of a failed run is one line (one '\n', at the end) that mentions `name`.
bool is_one_line_naming(const std::string& err, const std::string& name);

}  // namespace redmill::reliability
