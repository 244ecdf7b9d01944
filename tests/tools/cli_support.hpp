#pragma once
// Support of the CLI tests: runs the built `redmill` (REDMILL_EXE) in a folder as a user does,
// reads its CSV output, and the small stability job of the plot and output-format tests.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

namespace redmill::testing {

struct CliRun {
  int exit_code = -1;
  std::string out, err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// `program args...` (program: a path) in `dir`; `extra_env` ("NAME=value") replaces those
// variables.
inline CliRun run_program(const std::filesystem::path& dir, const std::string& program,
                          const std::vector<std::string>& args,
                          const std::vector<std::string>& extra_env = {}) {
  const auto out_path = dir / ".cli_stdout", err_path = dir / ".cli_stderr";
  std::vector<std::string> argv_s{program};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_s = extra_env;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string entry(*e);
    bool replaced = false;
    for (const auto& x : extra_env) {
      replaced = replaced || entry.substr(0, entry.find('=')) == x.substr(0, x.find('='));
    }
    if (!replaced) env_s.push_back(entry);
  }
  std::vector<char*> envp;
  for (auto& e : env_s) envp.push_back(e.data());
  envp.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_addopen(&actions, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_addchdir_np(&actions, dir.c_str());
  pid_t pid = 0;
  CliRun r;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    r.err = "posix_spawn failed";
    return r;
  }
  int status = 0;
  waitpid(pid, &status, 0);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = slurp(out_path);
  r.err = slurp(err_path);
  std::filesystem::remove(out_path);
  std::filesystem::remove(err_path);
  return r;
}

// `redmill args...` in `dir`; `extra_env` ("NAME=value") replaces those variables.
inline CliRun run_redmill(const std::filesystem::path& dir, const std::vector<std::string>& args,
                          const std::vector<std::string>& extra_env = {}) {
  return run_program(dir, REDMILL_EXE, args, extra_env);
}

inline std::string describe(const CliRun& r) {
  return "exit " + std::to_string(r.exit_code) + "\nstdout: " + r.out + "\nstderr: " + r.err;
}

inline void write_file(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

inline bool have_gnuplot() {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return false;
  std::istringstream folders(path);
  for (std::string folder; std::getline(folders, folder, ':');) {
    if (!folder.empty() &&
        ::access((std::filesystem::path(folder) / "gnuplot").c_str(), X_OK) == 0) {
      return true;
    }
  }
  return false;
}

inline std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream ls(line);
    while (std::getline(ls, cell, ',')) cells.push_back(cell);
    if (line.back() == ',') cells.emplace_back();
    rows.push_back(cells);
  }
  return rows;
}

// A 3-tooth 6 mm slot on two 250 Hz modes; lobes.depth_max_mm = 0.6 mm is below the 1.3 mm
// lobe peak near 4900 rpm, so some speeds are stable up to the cap.
inline constexpr const char* kStabilityJob = R"(
[tool]
teeth = 3
diameter_mm = 6.0
helix_deg = 0.0

[material]
kt_n_per_mm2 = 1661.8
kr_n_per_mm2 = 1240.8

[cut]
milling = "slot"
radial_depth_mm = 6.0
spindle_rpm = 5000
axial_depth_mm = 0.2
feed_per_tooth_mm = 0.008
)";
inline constexpr const char* kModes = R"(
[[modes.x]]
f_hz = 250.0
zeta = 0.04
stiffness_n_per_m = 5.0e6

[[modes.y]]
f_hz = 250.0
zeta = 0.04
stiffness_n_per_m = 5.0e6

[lobes]
rpm_min = 2000
rpm_max = 12000
rpm_points = 24
depth_max_mm = 0.6
)";
inline constexpr double kDepthCapMm = 0.6;

}  // namespace redmill::testing
