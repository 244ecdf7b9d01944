#include "tools/optimize_plots.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <string>

#include "modal/atomic_write.hpp"
#include "modal/number_format.hpp"
#include "tools/command_registry.hpp"
#include "tools/gnuplot_plot.hpp"

namespace redmill::cli {
namespace {

namespace fs = std::filesystem;

double deg(double rad) { return rad * 180.0 / std::numbers::pi; }

std::string objective_label(planner::Objective objective) {
  switch (objective) {
    case planner::Objective::kRa:
      return "objective: Ra of the finished wall (µm)";
    case planner::Objective::kSle:
      return "objective: largest surface location error (µm)";
    case planner::Objective::kDri:
      break;
  }
  return "objective: DRI, mean peak-to-valley normal vibration (µm)";
}

// One block per CL point: gamma_deg value(candidate); a value that is not finite breaks the line.
template <class Value>
PlotData per_point_data(const OptimizePlotInputs& in, const std::string& columns, Value value) {
  PlotData data;
  const auto& plan = *in.plan;
  for (std::size_t p = 0; p < plan.candidates.size(); ++p) {
    if (p > 0) data.next_block();
    data.comment(fmt::format("index {}: CL point {}: gamma_deg {}", p, in.point_ids[p], columns));
    for (const auto& c : plan.candidates[p]) data.row({deg(c.gamma_rad), value(c)});
  }
  return data;
}

// `plot` clauses of every point block, column `column`, one colour per point.
std::string per_point_clauses(const OptimizePlotInputs& in, int column, bool titles) {
  std::string text;
  for (std::size_t p = 0; p < in.point_ids.size(); ++p) {
    text += fmt::format("{}data_file index {} using 1:{} with linespoints lt {} pt 7 ps 0.5 {}",
                        p ? ", " : "", p, column, p + 1,
                        titles ? fmt::format("title '{}'", in.point_ids[p]) : "notitle");
  }
  return text;
}

// The gamma axis over the plan's whole grid, infeasible ends included.
std::string gamma_axis(const planner::GammaPlan& plan) {
  std::string axis = "set xlabel 'redundant angle γ (deg)'\nset xtics 10\n";
  if (plan.gammas_rad.size() >= 2) {
    axis += "set xrange [" + format_number(deg(plan.gammas_rad.front())) + ":" +
            format_number(deg(plan.gammas_rad.back())) + "]\n";
  }
  return axis;
}
// Room on the right for the key of up to 15 points, the same on every panel.
constexpr const char* kPointKey =
    "set lmargin at screen 0.09\nset rmargin at screen 0.86\n"
    "set key outside right top vertical title 'CL point' width -2\n";

void objective_plot(const fs::path& folder, const OptimizePlotInputs& in) {
  Plot plot;
  plot.image = folder / "objective_vs_gamma.png";
  plot.data = per_point_data(
      in, "objective_um (stable, feasible gamma only)",
      [](const planner::GammaCandidate& c) { return c.feasible() ? c.objective : NAN; });
  plot.data.next_block();
  plot.data.comment(
      fmt::format("index {}: the chosen gamma: gamma_deg objective_um", in.point_ids.size()));
  for (const auto& point : in.plan->points) {
    if (point.chosen < 0) continue;
    const auto& c = in.plan->candidates[point.point][point.chosen];
    plot.data.row({deg(c.gamma_rad), c.objective});
    plot.data.gap();
  }
  plot.commands = fmt::format(
      "set title 'objective against γ (stable, feasible γ only; lines break at the others)'\n{}{}"
      "set ylabel '{}'\nplot {}, data_file index {} using 1:2 with points pt 6 ps 2 lw 2 "
      "lc rgb 'black' title 'chosen'\n",
      gamma_axis(*in.plan), kPointKey, objective_label(in.objective),
      per_point_clauses(in, 2, true), in.point_ids.size());
  draw_plot("optimize", plot);
}

void spectral_radius_plot(const fs::path& folder, const OptimizePlotInputs& in) {
  Plot plot;
  plot.image = folder / "spectral_radius_vs_gamma.png";
  plot.data = per_point_data(in, "spectral_radius (blank: not computed)",
                             [](const planner::GammaCandidate& c) { return c.spectral_radius; });
  plot.commands = fmt::format(
      "set title 'spectral radius of the semi-discretization map (stable below 1)'\n{}{}"
      "set ylabel 'spectral radius ρ (-)'\n"
      "set arrow from graph 0, first 1 to graph 1, first 1 nohead dt 2 lw 1.5 lc rgb 'black'\n"
      "plot {}\n",
      gamma_axis(*in.plan), kPointKey, per_point_clauses(in, 2, true));
  draw_plot("optimize", plot);
}

void stiffness_plot(const fs::path& folder, const OptimizePlotInputs& in) {
  Plot plot;
  plot.image = folder / "stiffness_vs_gamma.png";
  plot.height_px = 860;
  const auto& plan = *in.plan;
  for (std::size_t p = 0; p < plan.candidates.size(); ++p) {
    if (p > 0) plot.data.next_block();
    plot.data.comment(fmt::format("index {}: CL point {}: gamma_deg kx_N_per_um ky_N_per_um", p,
                                  in.point_ids[p]));
    for (const auto& c : plan.candidates[p]) {
      plot.data.row({deg(c.gamma_rad), c.has_q ? c.stiffness_n_per_m[0] * 1e-6 : NAN,
                     c.has_q ? c.stiffness_n_per_m[1] * 1e-6 : NAN});
    }
  }
  plot.commands = fmt::format(
      "set multiplot layout 2,1 title 'predicted first-mode stiffness of the posture map'\n{}{}"
      "set title 'x (feed)'\nset ylabel 'k_x (N/µm)'\nplot {}\n"
      "set title 'y (normal)'\nset ylabel 'k_y (N/µm)'\nunset key\nplot {}\nunset multiplot\n",
      gamma_axis(*in.plan), kPointKey, per_point_clauses(in, 2, true),
      per_point_clauses(in, 3, false));
  draw_plot("optimize", plot);
}

// Lobes of the first cutting point at the chosen gamma beside gamma = 0.
void lobes_plot(const fs::path& folder, const OptimizePlotInputs& in,
                const ProgressCallback& progress) {
  const auto& plan = *in.plan;
  const std::size_t at = in.lobe_point;
  if (!in.modes || !plan.success || at >= plan.points.size() || plan.points[at].gamma_zero < 0) {
    return;
  }
  const auto& point = plan.points[at];
  const auto& chosen = plan.candidates[at][point.chosen];
  const auto& zero = plan.candidates[at][point.gamma_zero];
  if (!zero.has_q) return;
  std::vector<stability::LobeResult> results;
  for (const auto* c : {&chosen, &zero}) {
    stability::MillingJob lobe_job = in.job;
    auto modes = in.modes(c->q);
    if (!modes) throw CommandError(modes.error().message, 1);
    lobe_job.modes = *modes;
    auto lobes = stability::stability_lobes(lobe_job, in.lobes, in.sdm, progress);
    if (!lobes) throw CommandError(lobes.error().message, 1);
    results.push_back(std::move(*lobes));
  }
  std::string csv = "spindle_rpm,depth_limit_mm_chosen,depth_limit_mm_gamma0\n";
  for (std::size_t i = 0; i < results[0].points.size(); ++i) {
    csv += format_number(results[0].points[i].spindle_rpm) + ',' +
           format_number(results[0].points[i].depth_limit_m * 1e3) + ',' +
           format_number(results[1].points[i].depth_limit_m * 1e3) + '\n';
  }
  if (auto ok = write_text_atomically(folder / "lobes_point1.csv", csv); !ok) {
    throw CommandError(ok.error().message, 1);
  }

  Plot plot;
  plot.image = folder / "lobes_point1.png";
  double depth_hi_mm = 0.0;
  const char* const names[] = {"the chosen gamma", "gamma = 0"};
  for (int k = 0; k < 2; ++k) {
    if (k > 0) plot.data.next_block();
    plot.data.comment(
        fmt::format("index {}: lobes at {}: spindle_rpm depth_limit_mm (speeds "
                    "stable up to depth_max_mm are left out)",
                    k, names[k]));
    for (const auto& p : results[k].points) {
      if (!p.unstable_found) {
        plot.data.gap();
        continue;
      }
      plot.data.row({p.spindle_rpm, p.depth_limit_m * 1e3});
      depth_hi_mm = std::max(depth_hi_mm, p.depth_limit_m * 1e3);
    }
  }
  plot.data.next_block();
  plot.data.comment("index 2: the cut: spindle_rpm axial_depth_mm");
  plot.data.row({in.job.cut.spindle_rpm, in.job.cut.axial_depth_m * 1e3});
  depth_hi_mm = std::max(depth_hi_mm, in.job.cut.axial_depth_m * 1e3);
  plot.commands = fmt::format(
      "set title 'CL point {}: stability lobes at the chosen γ beside γ = 0'\n"
      "set xlabel 'spindle speed (rpm)'\nset ylabel 'critical axial depth (mm)'\n"
      "set autoscale xfix\nset yrange [0:{:.4g}]\nset key top left\n"
      "plot data_file index 0 using 1:2 with lines lt 1 title 'γ = {} deg (chosen)', "
      "data_file index 1 using 1:2 with lines lt 2 title 'γ = 0 deg', "
      "data_file index 2 using 1:2 with points pt 7 ps 1.5 lc rgb 'black' title 'cut'\n",
      in.point_ids[at], 1.15 * depth_hi_mm, format_number(deg(chosen.gamma_rad)));
  draw_plot("optimize", plot);
}

}  // namespace

void write_optimize_plots(const fs::path& folder, const OptimizePlotInputs& in,
                          const ProgressCallback& progress) {
  objective_plot(folder, in);
  spectral_radius_plot(folder, in);
  stiffness_plot(folder, in);
  lobes_plot(folder, in, progress);
}

}  // namespace redmill::cli
