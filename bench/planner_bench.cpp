// The gamma optimizer on a long path: 1000 CL points x 19 gamma values (-45..45 by 5 deg), each
// with IK, an IDW map prediction, the SDM spectral radius at the cut depth and, for stable nodes,
// the dynamic response (DRI, SLE, roughness). Target (issue 10): < 30 s on 2 cores.
//
// The cell is the synthetic paper cell of cellsim/ (ABB IRB 2400, 35 deg spindle bracket,
// wrist-compliance modes, 2.3 kg, zeta 0.04) without its spindle mode. The map is an IDW map of
// its ground truth sampled at the 15 test points x 9 gamma.
//   build-*/bench/redmill_planner_bench --benchmark_filter=Path1000
#include <benchmark/benchmark.h>

#include <time.h>

#include <cmath>

#include "bench/paper_cell_bench.hpp"
#include "cellsim/paper_cell.hpp"
#include "idw/posture_map.hpp"
#include "modal/constants.hpp"
#include "planner/gamma_planner.hpp"
#include "planner/planner_models.hpp"

namespace {

using namespace redmill;
using bench::paper_cut;

cellsim::PaperCell cell_without_spindle_mode() {
  cellsim::PaperCell cell = cellsim::paper_cell();
  cell.dynamics.spindle_mode = false;
  return cell;
}

struct Setup {
  cellsim::PaperCell cell = cell_without_spindle_mode();
  idw::PostureMap map;
  idw::PostureMap gp_map;  // the same samples, GP
  std::vector<planner::ClPoint> path;
};

Setup& setup() {
  static Setup s = [] {
    Setup out;
    // The map: the cell's ground truth at its 15 points x gamma -40..40 by 10, kinematics by the
    // planner.
    std::vector<idw::ModalSample> samples = bench::ground_truth_samples(out.cell);
    idw::MapSettings gp;
    gp.method = idw::MapMethod::kGaussianProcess;
    out.gp_map = *idw::PostureMap::build(samples, gp);
    out.map = *idw::PostureMap::build(std::move(samples), idw::MapSettings{});
    // 1000 CL points: a raster of slots over the paper's test area.
    for (int i = 0; i < 1000; ++i) {
      planner::ClPoint p;
      p.id = i + 1;
      const int row = i / 100, column = i % 100;
      p.position_m = {0.935 - 0.010 * row, -0.095 + 0.0006 * column, 0.1212};
      out.path.push_back(p);
    }
    return out;
  }();
  return s;
}

void run(benchmark::State& state, int points, int threads) {
  auto& s = setup();
  planner::PlannerInputs inputs;
  inputs.robot = &s.cell.robot;
  inputs.path.assign(s.path.begin(), s.path.begin() + points);
  inputs.job = paper_cut();
  inputs.modes = planner::modes_from_map(s.map);
  inputs.response = planner::dynamic_response_evaluator();
  planner::GammaSearchOptions options;
  options.threads = threads;
  int stable = 0;
  for (auto _ : state) {
    const auto plan = planner::plan_gamma(inputs, options);
    if (!plan || !plan->success) {
      state.SkipWithError(plan ? plan->message.c_str() : plan.error().message.c_str());
      return;
    }
    stable = 0;
    for (const auto& row : plan->candidates) {
      for (const auto& c : row) stable += c.stable ? 1 : 0;
    }
  }
  state.counters["nodes"] = points * 19.0;
  state.counters["stable_nodes"] = stable;
  state.counters["nodes_per_s"] =
      benchmark::Counter(points * 19.0, benchmark::Counter::kIsIterationInvariantRate);
}

// CPU time of the calling thread (one planner thread: every node is evaluated on it), robust to
// the machine's other load.
double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Uncertainty to the decision (issue 17): the GP map's plan without draws (today's plan) and with
// 32 joint posterior draws per node, one after the other in the same run, on one thread; counter
// `time_ratio` = with / without in thread CPU time (target <= 3).
void uncertainty_ratio(benchmark::State& state, const cellsim::PaperCell& cell,
                       const idw::PostureMap& gp_map, std::vector<planner::ClPoint> path) {
  planner::PlannerInputs inputs;
  inputs.robot = &cell.robot;
  inputs.path = std::move(path);
  inputs.job = paper_cut();
  inputs.modes = planner::modes_from_map(gp_map);
  inputs.reach = planner::reach_from_map(gp_map);
  inputs.response = planner::dynamic_response_evaluator();
  planner::GammaSearchOptions options;
  options.threads = 1;
  options.extrapolation = planner::Extrapolation::kFlag;
  double seconds[2] = {0.0, 0.0};
  options.hull_margin = state.range(0) != 0;
  int solved = 0, screened = 0, competing = 0, margins = 0;
  for (auto _ : state) {
    for (int with = 0; with < 2; ++with) {
      if (with == 1) inputs.mode_draws = planner::mode_draws_from_map(gp_map, 32);
      const double start = thread_cpu_seconds();
      const auto plan = planner::plan_gamma(inputs, options);
      seconds[with] = thread_cpu_seconds() - start;
      if (!plan || !plan->success) {
        state.SkipWithError(plan ? plan->message.c_str() : plan.error().message.c_str());
        return;
      }
      if (with == 0) continue;
      for (const auto& row : plan->candidates) {
        for (const auto& c : row) {
          if (c.stability_draws_evaluated == 32) ++solved;
          if (c.stability_draws_evaluated > 0 && c.stability_draws_evaluated < 32) ++screened;
          if (c.objective_draws > 0) ++competing;
          if (std::isfinite(c.extrapolation_margin)) ++margins;
        }
      }
    }
  }
  state.counters["cpu_seconds_point_values"] = seconds[0];
  state.counters["cpu_seconds_32_draws"] = seconds[1];
  state.counters["time_ratio"] = seconds[1] / seconds[0];
  state.counters["nodes_all_draws_solved"] = solved;
  state.counters["nodes_screened"] = screened;
  state.counters["nodes_objective_drawn"] = competing;
  state.counters["nodes_with_extrapolation_margin"] = margins;
}

void Path100GpUncertaintyRatio(benchmark::State& state) {
  auto& s = setup();
  uncertainty_ratio(state, s.cell, s.gp_map, {s.path.begin(), s.path.begin() + 100});
}

// The same on the oriented cell (the bundled one: two wrist modes and the spindle pair, with
// shapes; draws carry the GP map's shapes), its 100-point path fed along +y_base as the demo's.
void Path100OrientedGpUncertaintyRatio(benchmark::State& state) {
  static const auto oriented = [] {
    struct Oriented {
      cellsim::PaperCell cell = cellsim::paper_cell();
      idw::PostureMap gp_map;
    } out;
    out.cell.dynamics.model = cellsim::CellModel::kOriented;
    idw::MapSettings gp;
    gp.method = idw::MapMethod::kGaussianProcess;
    out.gp_map = *idw::PostureMap::build(bench::ground_truth_samples(out.cell), gp);
    return out;
  }();
  std::vector<planner::ClPoint> path(setup().path.begin(), setup().path.begin() + 100);
  for (auto& p : path) {
    p.axis = Eigen::Vector3d::UnitZ();
    p.feed_direction = Eigen::Vector3d::UnitY();
  }
  uncertainty_ratio(state, oriented.cell, oriented.gp_map, std::move(path));
}

// Baseline: one thread on a 100-point path (same per-node work), for the threading ratio.
void Path100OneThread(benchmark::State& state) { run(state, 100, 1); }
void Path100TwoThreads(benchmark::State& state) { run(state, 100, 2); }
void Path1000TwoThreads(benchmark::State& state) { run(state, 1000, 2); }

BENCHMARK(Path100OneThread)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK(Path100TwoThreads)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
// Argument: GammaSearchOptions::hull_margin (1 = the default, 0 = off).
BENCHMARK(Path100GpUncertaintyRatio)
    ->Arg(1)
    ->Arg(0)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();
BENCHMARK(Path100OrientedGpUncertaintyRatio)
    ->Arg(1)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();
BENCHMARK(Path1000TwoThreads)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
