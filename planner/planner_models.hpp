#pragma once
// The planner's adapters to the lower modules: tool-tip modes from a posture map, and the
// dynamic response (DRI, SLE, roughness) of stability/dynamic_response_index.hpp.
#include "idw/posture_map.hpp"
#include "planner/gamma_planner.hpp"
#include "stability/dynamic_response_index.hpp"

namespace redmill::planner {

// Modes predicted by the map at q (x = feed, y = normal); a prediction with no mode in either
// direction is an error. The map must outlive the function.
ModesAtPosture modes_from_map(const idw::PostureMap& map);

// The map's reach at q: nearest-sample distance, far flag, (GP) largest relative sd, the excess
// beyond the samples' joint box and the distance to their convex hull with its nearest point.
ReachAtPosture reach_from_map(const idw::PostureMap& map);

// Joint posterior draws of the modes at q (idw/posterior_draws.hpp: `draws` per posture, the same
// standard normals at every posture). Empty for a map without predictive variance (IDW): the
// planner then uses the point values. An oriented map's draws carry the shapes the map predicts
// at q (the shapes are not drawn). The map must outlive the function.
ModeDrawsAtPosture mode_draws_from_map(const idw::PostureMap& map, int draws);

// One stability::dynamic_response call per (point, gamma), with one workspace per thread.
ResponseEvaluatorFactory dynamic_response_evaluator(
    const stability::DynamicResponseOptions& options = {});

}  // namespace redmill::planner
