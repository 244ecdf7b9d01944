#pragma once
// The cut of one CL point: its milling frame and, when its FEDRAT is given, its feed per tooth.
#include "planner/cutting_frame.hpp"
#include "planner/gamma_planner.hpp"

namespace redmill::planner {

struct PointCut {
  CuttingFrame frame;
  stability::MillingJob job;
};

inline PointCut point_cut(const PlannerInputs& inputs, const ClPoint& point) {
  PointCut cut{cutting_frame(*inputs.robot, point), inputs.job};
  const double tooth_rate_hz = inputs.job.tool.teeth * inputs.job.cut.spindle_rpm / 60.0;
  if (point.feed_m_per_s > 0.0 && tooth_rate_hz > 0.0) {
    cut.job.cut.feed_per_tooth_m = point.feed_m_per_s / tooth_rate_hz;
  }
  return cut;
}

}  // namespace redmill::planner
