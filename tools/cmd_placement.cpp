// `redmill placement --job J.toml --x-mm A:B:N --y-mm A:B:N --rz-deg A:B:N --out DIR`: the gamma
// optimizer over a grid of workpiece placements (planner/placement.hpp), ranked; writes
// DIR/placements.csv, summary.json, best/ (the best placement's plan and robot) and the heat map
// placements.png (gnuplot, when installed). The folder is replaced whole.
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "modal/atomic_write.hpp"
#include "modal/constants.hpp"
#include "modal/number_format.hpp"
#include "modal/number_list.hpp"
#include "planner/placement.hpp"
#include "planner/placement_io.hpp"
#include "planner/planner_models.hpp"
#include "tools/command_registry.hpp"
#include "tools/gnuplot_plot.hpp"
#include "tools/optimize_run.hpp"
#include "tools/ranks/ranks.hpp"
#include "tools/terminal.hpp"

namespace redmill::cli {
namespace {

// Work beyond this many seconds (estimated from the first placement) needs --allow-large.
constexpr double kLargeRunSeconds = 3600.0;

// "A:B:N" -> N values from A to B inclusive; "A" -> {A}. `to_si` converts the unit.
std::vector<double> parse_axis(const std::string& option, const std::string& text, double to_si) {
  const auto bad = [&](const std::string& why) {
    return CommandError(option + " '" + text + "': " + why +
                        " (A, or A:B:N for N values from A to B)");
  };
  auto parsed = parse_number_list(text, option, NumberListFormat{":", std::nullopt});
  if (!parsed) throw CommandError(parsed.error().message);
  const std::vector<double>& parts = *parsed;
  if (parts.size() == 1) return {parts[0] * to_si};
  if (parts.size() != 3) throw bad("expected one value or three fields");
  const double a = parts[0];
  const double b = parts[1];
  const double n = parts[2];
  if (n < 1 || n != std::floor(n) || n > 10000) throw bad("N must be an integer from 1 to 10000");
  if (n == 1 && a != b) throw bad("N = 1 needs A = B");
  std::vector<double> values;
  const int count = static_cast<int>(n);
  for (int i = 0; i < count; ++i) {
    values.push_back((count == 1 ? a : a + (b - a) * i / (count - 1)) * to_si);
  }
  return values;
}

// The heat map: per (x, y) the lowest objective over the rotations (placements without a plan
// are left out).
void draw_heat_map(const std::filesystem::path& image, const planner::PlacementSearch& search,
                   const planner::PlacementSearchOptions& options, const std::string& objective) {
  Plot plot;
  plot.image = image;
  plot.data.comment("x_mm y_mm best_objective_over_rz rank_of_that_placement");
  for (const double dy : options.dy_m) {
    for (const double dx : options.dx_m) {
      double best = std::numeric_limits<double>::quiet_NaN();
      int rank = 0;
      for (const auto& o : search.outcomes) {
        if (o.placement.dx_m != dx || o.placement.dy_m != dy || !o.success) continue;
        if (!(o.objective_total >= best)) {
          best = o.objective_total;
          rank = o.rank;
        }
      }
      plot.data.row({dx * 1e3, dy * 1e3, best, static_cast<double>(rank)});
    }
  }
  plot.commands = fmt::format(
      "set title 'workpiece placements: best plan objective ({}) over rz'\n"
      "set xlabel 'x offset [mm]'\nset ylabel 'y offset [mm]'\nset cblabel 'sum of {}'\n"
      "set palette rgbformulae 33,13,10\nunset key\n"
      "set offsets graph 0.08, graph 0.08, graph 0.12, graph 0.08\n"
      "plot data_file using 1:2:3 with points pt 5 ps 3 palette notitle, \\\n"
      "     data_file using 1:2:(sprintf('%d', $4)) with labels offset 0,1.5 notitle\n",
      objective, objective);
  draw_plot("--out", plot);
}

void setup(CLI::App& root) {
  auto* command = root.add_subcommand(
      "placement",
      "Rank workpiece placements by their gamma plan (optimize over a grid of frames)");
  auto job_file = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto x_mm = std::make_shared<std::string>("0");
  auto y_mm = std::make_shared<std::string>("0");
  auto rz_deg = std::make_shared<std::string>("0");
  auto map_file = std::make_shared<std::string>();
  auto threads = std::make_shared<int>(-1);
  auto no_smooth = std::make_shared<bool>(false);
  auto no_plots = std::make_shared<bool>(false);
  auto allow_large = std::make_shared<bool>(false);
  command->add_option("--job", *job_file, "Optimizer job TOML (as redmill optimize --job)")
      ->required();
  command->add_option("--out", *out, "Output folder")->required();
  command->add_option("--x-mm", *x_mm, "Workpiece x offsets in the base frame: A or A:B:N [mm]");
  command->add_option("--y-mm", *y_mm, "Workpiece y offsets in the base frame: A or A:B:N [mm]");
  command->add_option(
      "--rz-deg", *rz_deg,
      "Workpiece rotations about the vertical through its origin: A or A:B:N [deg]");
  command->add_option("--map", *map_file,
                      "Posture map (.h5, redmill map build) instead of the job's map / campaign");
  command->add_option("--threads", *threads, "Worker threads (0 = all cores)");
  command->add_flag("--no-smooth", *no_smooth, "Per-point optimum (gamma.smooth = false)");
  command->add_flag("--no-plots", *no_plots, "Do not draw the heat map (nor write its .dat/.gp)");
  command->add_flag("--allow-large", *allow_large,
                    "Go on when the search is estimated to take more than an hour");
  command->callback([=] {
    planner::PlacementSearchOptions options;
    // Over MPI ranks every rank reads the grid and the job; a rank that cannot stops them all.
    OptimizeRun run = ranks::agreed([&] {
      options.dx_m = parse_axis("--x-mm", *x_mm, 1e-3);
      options.dy_m = parse_axis("--y-mm", *y_mm, 1e-3);
      options.rz_rad = parse_axis("--rz-deg", *rz_deg, kPi / 180.0);
      unwrap(options.check());  // the grid, before the job's map is loaded
      if (!*no_plots) check_plot_path("--out", "placements.png");
      return read_optimize_job(*job_file, *map_file);
    });
    auto& job = run.job;
    if (*threads >= 0) job.options.threads = *threads;
    if (*no_smooth) job.options.smooth = false;
    options.gamma = job.options;
    check_run_sdm_work(run,
                       static_cast<double>(options.placement_count() * job.path.size() *
                                           job.options.gamma_grid().size()),
                       false, *allow_large);
    planner::PlannerInputs inputs = planner_inputs(run);
    inputs.group = ranks::group();  // the placements shared among the ranks
    // After the first placement the whole search's time is known (over ranks: rank 0's share of
    // the placements, each rank planning as many); a search of hours stops there, on every rank.
    const auto bar = terminal_progress_bar("placement");
    const auto start = std::chrono::steady_clock::now();
    double first_s = 0.0;
    double estimate_s = 0.0;
    const ProgressCallback progress = [&](const Progress& p) {
      if (p.done == 1 && p.total > 1 && !*allow_large) {
        first_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        estimate_s = first_s * static_cast<double>(p.total);
        if (estimate_s > kLargeRunSeconds) return false;
      }
      return !bar || bar(p);
    };
    const auto search = unwrap(planner::search_placements(inputs, options, progress));
    if (search.cancelled) {
      if (estimate_s > kLargeRunSeconds) {
        throw CommandError(fmt::format(
            "{} placements{} would take about {:.0f} min (first placement: {:.1f} s); the limit "
            "is {:.0f} min; use --allow-large to go on",
            options.placement_count(),
            ranks::size() > 1 ? fmt::format(" over {} ranks", ranks::size()) : std::string(),
            estimate_s / 60.0, first_s, kLargeRunSeconds / 60.0));
      }
      throw CommandError("placement: cancelled", 1);
    }
    if (ranks::rank() != 0) return;  // rank 0 holds the whole search and writes it
    unwrap(
        write_folder_atomically(*out, [&](const std::filesystem::path& folder) -> Expected<void> {
          unwrap(planner::write_placement_outputs(folder, search, options, job.path, job.robot,
                                                  run.sources));
          if (!*no_plots) {
            draw_heat_map(folder / "placements.png", search, options,
                          planner::to_string(job.options.objective));
          }
          return {};
        }));
    const auto* best = search.best();
    if (best == nullptr) {
      const auto& first = search.outcomes[static_cast<std::size_t>(search.ranking.front())];
      throw CommandError(run.sources.job + ": no placement of " +
                             std::to_string(search.outcomes.size()) +
                             " has a feasible plan; the least bad: " + first.message,
                         1);
    }
    std::printf("%s\n%zu placements, %d with a plan, %.1f s\n", run.sources.job.c_str(),
                search.outcomes.size(),
                static_cast<int>(std::count_if(search.outcomes.begin(), search.outcomes.end(),
                                               [](const auto& o) { return o.success; })),
                search.seconds);
    std::printf("%-5s %9s %9s %8s %14s %8s %9s\n", "rank", "x_mm", "y_mm", "rz_deg", "objective",
                "max_rho", "feasible");
    const std::size_t shown = std::min<std::size_t>(search.ranking.size(), 10);
    for (std::size_t r = 0; r < shown; ++r) {
      const auto& o = search.outcomes[static_cast<std::size_t>(search.ranking[r])];
      const auto cell = [](double v, const char* f) {
        return std::isfinite(v) ? fmt::format(fmt::runtime(f), v) : std::string("-");
      };
      std::printf("%-5d %9s %9s %8s %14s %8s %8.0f%%\n", o.rank,
                  format_number(o.placement.dx_m * 1e3).c_str(),
                  format_number(o.placement.dy_m * 1e3).c_str(),
                  format_number(rad_to_deg(o.placement.rz_rad)).c_str(),
                  cell(o.objective_total, "{:.6g}").c_str(),
                  cell(o.worst_spectral_radius, "{:.4f}").c_str(), 100.0 * o.feasible_fraction);
    }
  });
}

const bool registered = register_command("placement", setup);

}  // namespace
}  // namespace redmill::cli
