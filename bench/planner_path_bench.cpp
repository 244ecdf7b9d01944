// The gamma optimizer on a long finishing path (issue 19): a zig-zag over a 300 x 300 mm plate
// on the synthetic paper cell (cellsim/, the cell datasets/paper_cell is generated from), 19 gamma
// (-45..45 by 5 deg), SDM + dynamic response at every node, with the path shortcuts of
// GammaSearchOptions (warm-started eigen-solves, step-matrix reuse, adaptive evaluation) against
// the full evaluation.
//
//   build/bench/redmill_planner_path_bench [--points 100000] [--check-points 10000]
//       [--stride 8] [--reuse 1e-4] [--threads 2] [--chunk 32] [--csv FILE] [--check 0|1]
//       [--rho-tol 0.01] [--diagnose 0|1]
//
// 1. The full evaluation and the shortcuts on the first --check-points points: times, the gamma
//    sequences (must be identical), the largest spectral radius and objective differences.
// 2. The shortcuts on all --points points: time. The full evaluation of the whole path is
//    extrapolated from step 1 (time per point), and the ratio printed.
// Exit status 1 when a plan fails or the check differs.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <string>

#include "bench/paper_cell_bench.hpp"
#include "cellsim/paper_cell.hpp"
#include "idw/posture_map.hpp"
#include "modal/constants.hpp"
#include "planner/gamma_planner.hpp"
#include "planner/planner_models.hpp"

namespace {

using namespace redmill;
using bench::paper_cut;

// The map: the cell's ground truth, IDW (as planner_bench).
idw::PostureMap ground_truth_map(const cellsim::PaperCell& cell) {
  return *idw::PostureMap::build(bench::ground_truth_samples(cell), idw::MapSettings{});
}

// Zig-zag finishing passes along x over a 300 x 300 mm plate centred on the cell's test area,
// 1000 points a pass, passes 300 / (passes - 1) mm apart, alternating direction.
std::vector<planner::ClPoint> zigzag(int points) {
  const int per_pass = 1000;
  const int passes = std::max(1, (points + per_pass - 1) / per_pass);
  std::vector<planner::ClPoint> path;
  for (int i = 0; i < points; ++i) {
    const int pass = i / per_pass;
    int k = i % per_pass;
    if (pass % 2 == 1) k = per_pass - 1 - k;
    planner::ClPoint p;
    p.id = i + 1;
    const double x_mm = 735.0 + 300.0 * k / (per_pass - 1);
    const double y_mm = -215.0 + (passes > 1 ? 300.0 * pass / (passes - 1) : 0.0);
    p.position_m = Eigen::Vector3d(x_mm, y_mm, 121.2) / 1000.0;
    path.push_back(p);
  }
  return path;
}

struct Run {
  planner::GammaPlan plan;
  double seconds = 0.0;
  double cpu_seconds = 0.0;  // process CPU time (the machine may be shared)
};

Run run(const cellsim::PaperCell& cell, const idw::PostureMap& map,
        const std::vector<planner::ClPoint>& path, const planner::GammaSearchOptions& options) {
  planner::PlannerInputs inputs;
  inputs.robot = &cell.robot;
  inputs.path = path;
  inputs.job = paper_cut();
  inputs.modes = planner::modes_from_map(map);
  inputs.response = planner::dynamic_response_evaluator();
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  auto plan = planner::plan_gamma(inputs, options);
  Run out;
  out.cpu_seconds = double(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!plan) {
    std::fprintf(stderr, "plan: %s\n", plan.error().message.c_str());
    std::exit(1);
  }
  if (!plan->success) {
    std::fprintf(stderr, "plan failed: %.300s\n", plan->message.c_str());
    std::exit(1);
  }
  out.plan = std::move(*plan);
  return out;
}

void print(const char* name, const Run& r, int points) {
  const auto& s = r.plan.sweep;
  std::printf(
      "%-26s %7d points %8.1f s (CPU %.1f s, %.3f ms/node)  evaluated %lld interpolated %lld  "
      "solves %lld "
      "(warm %lld, %.2f Krylov vectors each) reused %lld\n",
      name, points, r.seconds, r.cpu_seconds,
      1e3 * r.cpu_seconds / double(points * r.plan.gammas_rad.size()), s.nodes_evaluated,
      s.nodes_interpolated, s.sdm_solves, s.sdm_warm_started,
      s.sdm_solves > 0 ? double(s.krylov_vectors) / double(s.sdm_solves) : 0.0, s.sdm_reused);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  int points = 100000;
  int check_points = 10000;
  planner::GammaSearchOptions full;
  full.threads = 2;
  full.chunk_points = 32;
  int stride = 8;
  double reuse = 1e-4;
  std::string csv;
  bool check = true;
  // --diagnose 1: on the full sub-path, why rows 8 points apart would not be interpolated.
  bool diagnose = false;
  double rho_tolerance =
      planner::GammaSearchOptions{}.adaptive_rho_tolerance;  // --check 0: the shortcuts on the
                                                             // whole path only (for profiling)
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    const char* value = argv[i + 1];
    if (key == "--points")
      points = std::atoi(value);
    else if (key == "--check-points")
      check_points = std::atoi(value);
    else if (key == "--stride")
      stride = std::atoi(value);
    else if (key == "--reuse")
      reuse = std::atof(value);
    else if (key == "--threads")
      full.threads = std::atoi(value);
    else if (key == "--csv")
      csv = value;
    else if (key == "--chunk")
      full.chunk_points = std::atoi(value);
    else if (key == "--rho-tol")
      rho_tolerance = std::atof(value);
    else if (key == "--check")
      check = std::atoi(value) != 0;
    else {
      std::fprintf(stderr, "unknown option %s\n", key.c_str());
      return 2;
    }
  }
  planner::GammaSearchOptions fast = full;
  fast.sdm.warm_start = true;
  fast.sdm.reuse_tolerance = reuse;
  fast.adaptive_stride = stride;
  fast.adaptive_rho_tolerance = rho_tolerance;

  cellsim::PaperCell cell = cellsim::paper_cell();
  cell.dynamics.spindle_mode = false;
  const idw::PostureMap map = ground_truth_map(cell);
  const std::vector<planner::ClPoint> path = zigzag(points);
  if (!csv.empty()) {  // the generated path, in the optimizer's CSV form
    std::ofstream out(csv);
    out << "x_mm,y_mm,z_mm,i,j,k\n";
    for (const auto& p : path) {
      out << p.position_m.x() * 1e3 << ',' << p.position_m.y() * 1e3 << ','
          << p.position_m.z() * 1e3 << ",0,0,1\n";
    }
  }
  std::printf(
      "zig-zag path over 300 x 300 mm, %d points x %zu gamma, %d threads; shortcuts: "
      "warm start, reuse tolerance %g, adaptive stride %d (rho tol %g, dri tol %g)\n",
      points, full.gamma_grid().size(), full.threads, reuse, stride, fast.adaptive_rho_tolerance,
      fast.adaptive_dri_tolerance);

  if (!check) {
    print("shortcuts (whole path)", run(cell, map, path, fast), points);
    return 0;
  }
  const std::vector<planner::ClPoint> sub(path.begin(),
                                          path.begin() + std::min(points, check_points));
  const int n_sub = static_cast<int>(sub.size());
  const Run full_sub = run(cell, map, sub, full);
  print("full (check sub-path)", full_sub, n_sub);
  if (diagnose) {
    int best = 0, reason = 0, rho_diff = 0, rho_one = 0, dri = 0, pairs = 0;
    const auto& c = full_sub.plan.candidates;
    for (int p = 0; p + 8 < n_sub; p += 8) {
      ++pairs;
      if (full_sub.plan.points[p].per_point_best != full_sub.plan.points[p + 8].per_point_best)
        ++best;
      bool r = false, d = false, o = false, q = false;
      for (std::size_t g = 0; g < c[p].size(); ++g) {
        const auto& a = c[p][g];
        const auto& b = c[p + 8][g];
        if (a.reason != b.reason) r = true;
        if (std::isfinite(a.spectral_radius) && std::isfinite(b.spectral_radius)) {
          if (std::abs(a.spectral_radius - b.spectral_radius) > rho_tolerance) d = true;
          if (std::abs(a.spectral_radius - 1) <= rho_tolerance ||
              std::abs(b.spectral_radius - 1) <= rho_tolerance)
            o = true;
        }
        if (a.has_response && b.has_response &&
            std::abs(a.objective - b.objective) > 0.02 * std::max(a.objective, b.objective))
          q = true;
      }
      reason += r;
      rho_diff += d;
      rho_one += o;
      dri += q;
    }
    std::printf("diag pairs %d: best %d reason %d rho_diff %d rho_near_1 %d dri %d\n", pairs, best,
                reason, rho_diff, rho_one, dri);
  }
  const Run fast_sub = run(cell, map, sub, fast);
  print("shortcuts (check sub-path)", fast_sub, n_sub);
  int differing = 0;
  double max_rho = 0.0, max_dri_rel = 0.0;
  for (int p = 0; p < n_sub; ++p) {
    if (full_sub.plan.points[p].chosen != fast_sub.plan.points[p].chosen) {
      if (++differing <= 5)
        std::printf("  point %d: gamma index %d (full) vs %d (shortcuts)\n", p + 1,
                    full_sub.plan.points[p].chosen, fast_sub.plan.points[p].chosen);
    }
    for (std::size_t g = 0; g < full_sub.plan.gammas_rad.size(); ++g) {
      const auto& a = full_sub.plan.candidates[p][g];
      const auto& b = fast_sub.plan.candidates[p][g];
      if (a.reason != b.reason && ++differing <= 5) {
        std::printf("  point %d gamma %zu: %s (rho %.6f) vs %s (rho %.6f%s)\n", p + 1, g,
                    planner::to_string(a.reason), a.spectral_radius, planner::to_string(b.reason),
                    b.spectral_radius, b.interpolated ? ", interpolated" : "");
      }
      if (std::isfinite(a.spectral_radius) && std::isfinite(b.spectral_radius))
        max_rho = std::max(max_rho, std::abs(a.spectral_radius - b.spectral_radius));
      if (a.has_response && b.has_response)
        max_dri_rel =
            std::max(max_dri_rel, std::abs(a.response.dri - b.response.dri) / a.response.dri);
    }
  }
  std::printf(
      "check on %d points: %d differing choices or reasons, max |d rho| %.3g, max "
      "relative |d dri| %.3g\n",
      n_sub, differing, max_rho, max_dri_rel);
  if (points > n_sub) {
    const Run fast_all = run(cell, map, path, fast);
    print("shortcuts (whole path)", fast_all, points);
    const double full_extrapolated = full_sub.seconds * points / n_sub;
    const double full_cpu_extrapolated = full_sub.cpu_seconds * points / n_sub;
    std::printf(
        "full evaluation of the whole path, extrapolated from the sub-path: %.1f s "
        "(CPU %.1f s); ratio full / shortcuts %.2f (CPU %.2f)\n",
        full_extrapolated, full_cpu_extrapolated, full_extrapolated / fast_all.seconds,
        full_cpu_extrapolated / fast_all.cpu_seconds);
  } else {
    std::printf("ratio full / shortcuts %.2f (CPU %.2f)\n", full_sub.seconds / fast_sub.seconds,
                full_sub.cpu_seconds / fast_sub.cpu_seconds);
  }
  return differing == 0 ? 0 : 1;
}
