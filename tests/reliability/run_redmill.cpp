#include "tests/reliability/run_redmill.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

extern char** environ;

namespace redmill::reliability {

namespace fs = std::filesystem;

bool have_strace() {
  return std::string(REDMILL_STRACE).find("NOTFOUND") == std::string::npos &&
         !std::string(REDMILL_STRACE).empty();
}

Outcome run_redmill(const fs::path& dir, const std::vector<std::string>& args,
                    const std::vector<std::string>& strace_options, double timeout_s) {
  const fs::path out_path = dir / ".run_stdout", err_path = dir / ".run_stderr";
  std::vector<std::string> words;
  if (!strace_options.empty()) {
    words = {REDMILL_STRACE, "-f"};
    if (std::find(strace_options.begin(), strace_options.end(), "-o") == strace_options.end()) {
      words.insert(words.end(), {"-o", "/dev/null"});
    }
    words.insert(words.end(), strace_options.begin(), strace_options.end());
  }
  words.emplace_back(REDMILL_EXE);
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_addopen(&actions, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_addchdir_np(&actions, dir.c_str());
  Outcome outcome;
  pid_t pid = 0;
  // LeakSanitizer cannot run under ptrace: a sanitizer build traced by strace would abort at exit.
  // Under strace the child runs without the leak check (every other run keeps it).
  std::vector<std::string> environment;
  for (char** e = environ; *e != nullptr; ++e) {
    if (strace_options.empty() || std::string(*e).rfind("ASAN_OPTIONS=", 0) != 0) {
      environment.emplace_back(*e);
    }
  }
  if (!strace_options.empty()) {
    const char* asan = std::getenv("ASAN_OPTIONS");
    environment.push_back(std::string("ASAN_OPTIONS=") + (asan != nullptr ? asan : "") +
                          (asan != nullptr && *asan != '\0' ? ":" : "") + "detect_leaks=0");
  }
  std::vector<char*> envp;
  for (auto& e : environment) envp.push_back(e.data());
  envp.push_back(nullptr);
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    outcome.err = "posix_spawn failed";
    return outcome;
  }
  int status = 0;
  if (timeout_s > 0.0) {
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (waitpid(pid, &status, WNOHANG) == 0) {
      if (std::chrono::steady_clock::now() > deadline) {
        outcome.timed_out = true;
        ::kill(pid, SIGKILL);
        waitpid(pid, &status, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  } else {
    waitpid(pid, &status, 0);
  }
  if (WIFEXITED(status)) outcome.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) outcome.signal = WTERMSIG(status);
  outcome.out = slurp(out_path);
  outcome.err = slurp(err_path);
  // strace reports a tracee killed by a signal by ending itself the same way; a shell-style
  // exit code 128+N from it is read as that signal as well.
  if (!strace_options.empty() && outcome.exit_code > 128 && outcome.exit_code < 160) {
    outcome.signal = outcome.exit_code - 128;
  }
  fs::remove(out_path);
  fs::remove(err_path);
  return outcome;
}

std::string describe(const Outcome& outcome) {
  return "exit " + std::to_string(outcome.exit_code) + ", signal " +
         std::to_string(outcome.signal) + ", stderr: " + outcome.err;
}

std::vector<fs::path> temporaries_in(const fs::path& dir) {
  std::vector<fs::path> found;
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(dir, ec)) {
    if (e.path().filename().string().find(".tmp.") != std::string::npos) found.push_back(e.path());
  }
  return found;
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

bool is_one_line_naming(const std::string& err, const std::string& name) {
  return !err.empty() && err.back() == '\n' && std::count(err.begin(), err.end(), '\n') == 1 &&
         err.find(name) != std::string::npos;
}

}  // namespace redmill::reliability
