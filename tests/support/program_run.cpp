#include "tests/support/program_run.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <csignal>
#include <fstream>
#include <sstream>
#include <thread>

extern char** environ;

namespace redmill::testing {

namespace {

namespace fs = std::filesystem;

std::string read_and_remove(const fs::path& path) {
  std::string text;
  {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    text = s.str();
  }
  std::error_code ignored;
  fs::remove(path, ignored);
  return text;
}

std::string name_of(const std::string& entry) { return entry.substr(0, entry.find('=')); }

// The inherited environment with the entries of `env` in place of those of the same name.
std::vector<std::string> environment_with(const std::vector<std::string>& env) {
  std::vector<std::string> entries = env;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string entry(*e);
    bool replaced = false;
    for (const auto& x : env) replaced = replaced || name_of(entry) == name_of(x);
    if (!replaced) entries.push_back(entry);
  }
  return entries;
}

std::vector<char*> pointers_to(std::vector<std::string>& words) {
  std::vector<char*> pointers;
  for (auto& w : words) pointers.push_back(w.data());
  pointers.push_back(nullptr);
  return pointers;
}

// Waits for `pid`; with timeout_s > 0 kills it (SIGKILL) once that has passed.
int wait_for(pid_t pid, double timeout_s, bool& timed_out) {
  int status = 0;
  if (timeout_s <= 0.0) {
    waitpid(pid, &status, 0);
    return status;
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      timed_out = true;
      ::kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return status;
}

}  // namespace

ProgramRun run_program(const fs::path& dir, const std::string& program,
                       const std::vector<std::string>& args, const RunSettings& settings) {
  const fs::path out_path = dir / ".cli_stdout", err_path = dir / ".cli_stderr";
  std::vector<std::string> words{program};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<std::string> environment = environment_with(settings.env);
  const std::vector<char*> argv = pointers_to(words), envp = pointers_to(environment);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_addopen(&actions, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_addchdir_np(&actions, dir.c_str());
  ProgramRun run;
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    run.err = "posix_spawn failed";
    return run;
  }
  const int status = wait_for(pid, settings.timeout_s, run.timed_out);
  if (WIFEXITED(status)) run.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) {
    run.signal = WTERMSIG(status);
    run.exit_code = 128 + run.signal;
  }
  run.out = read_and_remove(out_path);
  run.err = read_and_remove(err_path);
  return run;
}

std::string describe(const ProgramRun& run) {
  return "exit " + std::to_string(run.exit_code) + ", signal " + std::to_string(run.signal) +
         (run.timed_out ? " (timed out)" : "") + "\nstdout: " + run.out + "\nstderr: " + run.err;
}

}  // namespace redmill::testing
