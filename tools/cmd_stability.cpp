// `redmill stability --job J.toml [--out R.json]`: spectral radius of the semi-discretization
// map at the job's spindle speed and axial depth.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "stability/job_file.hpp"
#include "stability/sdm.hpp"
#include "tools/command_registry.hpp"
#include "tools/progress_heartbeat.hpp"
#include "tools/sdm_work_limit.hpp"
#include "tools/terminal.hpp"
#include "tools/work_limit.hpp"

namespace redmill::cli {
namespace {

void setup(CLI::App& root) {
  auto* cmd = root.add_subcommand(
      "stability", "Spectral radius of the milling Floquet map (semi-discretization) at one cut");
  auto job_path = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto allow_large = std::make_shared<bool>(false);
  cmd->add_option("--job", *job_path, "Stability job (TOML, docs/interface.md \"Job files\")")
      ->required();
  cmd->add_option("--out", *out, "Write the JSON here instead of standard output");
  add_allow_large_flag(cmd, *allow_large);
  cmd->callback([job_path, out, allow_large] {
    auto job = stability::read_job_file(*job_path);
    if (!job) throw CommandError(job.error().message);
    check_sdm_work(job->job, job->sdm, {*job_path, "cut.spindle_rpm"}, *allow_large);
    const SdmSolveSize size = sdm_solve_size(job->job, job->sdm);
    auto result =
        with_heartbeat(terminal_progress_bar("stability"), size.description, size.estimated_s,
                       [&] { return stability::sdm_stability(job->job, job->sdm); });
    if (!result) throw CommandError(*job_path + ": " + result.error().message);
    const auto mu = result->critical_multiplier;
    nlohmann::json json = {
        {"spectral_radius", result->spectral_radius},
        {"stable", result->stable},
        {"method", result->method()},
        {"steps", result->steps},
        {"cutting_steps", result->cutting_steps},
        {"map_dimension", result->map_dimension},
        {"automatic_steps", job->sdm.steps == 0},
        {"critical_multiplier", {{"re", mu.real()}, {"im", mu.imag()}}},
        {"spindle_rpm", job->job.cut.spindle_rpm},
        {"axial_depth_mm", job->job.cut.axial_depth_m * 1e3},
    };
    write_json(*out, json);
  });
}

const bool registered = register_command("stability", setup);

}  // namespace
}  // namespace redmill::cli
