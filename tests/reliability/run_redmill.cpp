#include "tests/reliability/run_redmill.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace redmill::reliability {

namespace fs = std::filesystem;

bool have_strace() {
  return std::string(REDMILL_STRACE).find("NOTFOUND") == std::string::npos &&
         !std::string(REDMILL_STRACE).empty();
}

ProgramRun run_redmill(const fs::path& dir, const std::vector<std::string>& args,
                       const std::vector<std::string>& strace_options, double timeout_s) {
  testing::RunSettings settings;
  settings.timeout_s = timeout_s;
  if (strace_options.empty()) return testing::run_program(dir, REDMILL_EXE, args, settings);
  std::vector<std::string> words{"-f"};
  if (std::find(strace_options.begin(), strace_options.end(), "-o") == strace_options.end()) {
    words.insert(words.end(), {"-o", "/dev/null"});
  }
  words.insert(words.end(), strace_options.begin(), strace_options.end());
  words.emplace_back(REDMILL_EXE);
  words.insert(words.end(), args.begin(), args.end());
  // LeakSanitizer cannot run under ptrace: a sanitizer build traced by strace would abort at exit.
  // Under strace the child runs without the leak check (every other run keeps it).
  const char* asan = std::getenv("ASAN_OPTIONS");
  settings.env.push_back(std::string("ASAN_OPTIONS=") + (asan != nullptr ? asan : "") +
                         (asan != nullptr && *asan != '\0' ? ":" : "") + "detect_leaks=0");
  testing::ProgramRun run = testing::run_program(dir, REDMILL_STRACE, words, settings);
  // strace reports a tracee killed by a signal by ending itself the same way; a shell-style
  // exit code 128+N from it is read as that signal as well.
  if (run.signal == 0 && run.exit_code > 128 && run.exit_code < 160) {
    run.signal = run.exit_code - 128;
  }
  return run;
}

std::vector<fs::path> temporaries_in(const fs::path& dir) {
  std::vector<fs::path> found;
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(dir, ec)) {
    if (e.path().filename().string().find(".tmp.") != std::string::npos) found.push_back(e.path());
  }
  return found;
}

bool is_one_line_naming(const std::string& err, const std::string& name) {
  return !err.empty() && err.back() == '\n' && std::count(err.begin(), err.end(), '\n') == 1 &&
         err.find(name) != std::string::npos;
}

}  // namespace redmill::reliability
