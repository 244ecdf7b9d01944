#include "planner/planner_models.hpp"

#include <algorithm>
#include <memory>
#include <string>

#include "idw/posterior_draws.hpp"
#include "planner/sample_hull.hpp"

namespace redmill::planner {

ModesAtPosture modes_from_map(const idw::PostureMap& map) {
  return [&map](const robot::JointVector& q) -> Expected<stability::ToolTipModes> {
    const idw::MapPrediction prediction = map.predict(q);
    stability::ToolTipModes modes;
    if (!prediction.shapes.empty()) {  // oriented map: base-frame shapes
      for (std::size_t r = 0; r < prediction.shapes.size(); ++r) {
        modes.oriented.push_back({prediction.modes[0][r].mode, prediction.shapes[r]});
      }
      return modes;
    }
    for (const auto& mode : prediction.modes[0]) modes.x.push_back(mode.mode);
    for (const auto& mode : prediction.modes[1]) modes.y.push_back(mode.mode);
    if (modes.x.empty() && modes.y.empty()) {
      return fail("map: predicts no mode at this posture");
    }
    return modes;
  };
}

ReachAtPosture reach_from_map(const idw::PostureMap& map) {
  const robot::JointVector low = map.joint_min_rad(), high = map.joint_max_rad();
  std::vector<robot::JointVector> samples;
  for (const auto& s : map.samples()) samples.push_back(s.q_rad);
  return [&map, low, high, samples](const robot::JointVector& q) {
    const idw::MapPrediction prediction = map.predict(q);
    MapReach reach;
    reach.sample_box_excess_rad =
        std::max(0.0, std::max((low - q).maxCoeff(), (q - high).maxCoeff()));
    const HullDistance hull = distance_to_sample_hull(samples, q, map.settings().idw.metric);
    reach.sample_hull_distance_rad = hull.distance_rad;
    reach.hull_nearest_q = hull.nearest_q;
    reach.nearest_sample_distance_rad = prediction.nearest_distance_rad;
    reach.far = prediction.far;
    reach.modes_missing_at_nearest = static_cast<int>(prediction.missing_at_nearest.size());
    reach.far_distance_rad = map.far_distance_rad();
    if (map.settings().method == idw::MapMethod::kGaussianProcess) {
      reach.relative_sd = prediction.max_relative_std;
    }
    return reach;
  };
}

ModeDrawsAtPosture mode_draws_from_map(const idw::PostureMap& map, int draws) {
  auto sampler = idw::PosteriorSampler::make(map, draws);
  if (!sampler) return {};
  auto shared = std::make_shared<const idw::PosteriorSampler>(std::move(*sampler));
  // An oriented map draws f, zeta and k of its tracked modes (the x list); their shapes are the
  // map's prediction at q (IDW-weighted, not drawn), as modes_from_map gives them.
  const idw::PostureMap* oriented = map.oriented() ? &map : nullptr;
  return [shared,
          oriented](const robot::JointVector& q) -> Expected<std::vector<stability::ToolTipModes>> {
    std::vector<Eigen::Vector3d> shapes;
    if (oriented != nullptr) shapes = oriented->predict(q).shapes;
    std::vector<stability::ToolTipModes> out;
    for (auto& draw : shared->draw(q)) {
      stability::ToolTipModes modes;
      if (oriented != nullptr) {
        if (draw[0].size() != shapes.size()) {
          return fail("map: an oriented draw has " + std::to_string(draw[0].size()) +
                      " modes for " + std::to_string(shapes.size()) + " shapes");
        }
        for (std::size_t r = 0; r < shapes.size(); ++r) {
          modes.oriented.push_back({draw[0][r], shapes[r]});
        }
      } else {
        modes.x = std::move(draw[0]);
        modes.y = std::move(draw[1]);
      }
      out.push_back(std::move(modes));
    }
    return out;
  };
}

ResponseEvaluatorFactory dynamic_response_evaluator(
    const stability::DynamicResponseOptions& options) {
  return [options]() -> ResponseEvaluator {
    auto workspace = std::make_shared<stability::DynamicResponseWorkspace>();
    return [options, workspace](const stability::MillingJob& job) -> Expected<ResponseMetrics> {
      return stability::dynamic_response(job, options, *workspace);
    };
  };
}

}  // namespace redmill::planner
