#include "planner/internal/plan_codec.hpp"

namespace redmill::planner {
namespace {

// A new field of one of these types must be added to put() and get() below (else a run over
// several processes would lose it): the sizes are those of today's fields on x86-64 libstdc++.
#if defined(__x86_64__) && defined(__GLIBCXX__)
static_assert(sizeof(GammaCandidate) == 592, "GammaCandidate changed: update plan_codec.cpp");
static_assert(sizeof(PointPlan) == 64, "PointPlan changed: update plan_codec.cpp");
static_assert(sizeof(GammaPlan) == 384, "GammaPlan changed: update plan_codec.cpp");
static_assert(sizeof(ClPoint) == 96, "ClPoint changed: update plan_codec.cpp");
static_assert(sizeof(PlacementOutcome) == 304, "PlacementOutcome changed: update plan_codec.cpp");
#endif
// Sent whole: every field, present and future, as long as it stays trivially copyable.
static_assert(std::is_trivially_copyable_v<ResponseMetrics>);
static_assert(std::is_trivially_copyable_v<SweepStats>);

template <class Vector>
void put_vector(ByteWriter& out, const Vector& v) {
  out.put_doubles(v.data(), static_cast<std::size_t>(v.size()));
}
template <class Vector>
void get_vector(ByteReader& in, Vector& v) {
  in.get_doubles(v.data(), static_cast<std::size_t>(v.size()));
}

void put(ByteWriter& out, const ClPoint& point) {
  out.put(point.id);
  put_vector(out, point.position_m);
  put_vector(out, point.axis);
  out.put(point.line);
  out.put(point.rapid);
  out.put(point.feed_m_per_s);
  put_vector(out, point.feed_direction);
}

void get(ByteReader& in, ClPoint& point) {
  in.get(point.id);
  get_vector(in, point.position_m);
  get_vector(in, point.axis);
  in.get(point.line);
  in.get(point.rapid);
  in.get(point.feed_m_per_s);
  get_vector(in, point.feed_direction);
}

void put(ByteWriter& out, const PointPlan& point) {
  out.put(point.point);
  out.put(point.chosen);
  out.put(point.per_point_best);
  out.put(point.gamma_zero);
  out.put(point.joint_jump_rad);
  out.put(point.removed);
  out.put(point.uncovered_nodes);
}

void get(ByteReader& in, PointPlan& point) {
  in.get(point.point);
  in.get(point.chosen);
  in.get(point.per_point_best);
  in.get(point.gamma_zero);
  in.get(point.joint_jump_rad);
  in.get(point.removed);
  in.get(point.uncovered_nodes);
}

void put(ByteWriter& out, const std::string& text) { out.put(text); }
void get(ByteReader& in, std::string& text) { in.get(text); }
void put(ByteWriter& out, double value) { out.put(value); }
void get(ByteReader& in, double& value) { in.get(value); }

template <class T>
void put_list(ByteWriter& out, const std::vector<T>& items) {
  out.put(static_cast<std::uint64_t>(items.size()));
  for (const T& item : items) put(out, item);
}

// A count no larger than what is left to read (a damaged message does not allocate terabytes).
template <class T>
void get_list(ByteReader& in, std::vector<T>& items) {
  std::uint64_t size = 0;
  in.get(size);
  items.clear();
  for (std::uint64_t i = 0; i < size && in.ok(); ++i) get(in, items.emplace_back());
}

}  // namespace

void put(ByteWriter& out, const GammaCandidate& c) {
  out.put(c.point);
  out.put(c.gamma_rad);
  out.put(c.reason);
  out.put(c.has_q);
  put_vector(out, c.q);
  out.put(c.branch);
  out.put(c.manipulability);
  out.put(c.spectral_radius);
  out.put(c.stable);
  out.put(c.response);
  out.put(c.has_response);
  out.put(c.objective);
  out.put(c.stiffness_n_per_m);
  out.put(c.frequency_hz);
  out.put(c.detail);
  out.put(c.map_nearest_sample_distance_rad);
  out.put(c.map_relative_sd);
  out.put(c.extrapolated);
  out.put(c.sample_box_excess_rad);
  out.put(c.outside_sample_box);
  out.put(c.map_modes_missing);
  out.put(c.sample_hull_distance_rad);
  out.put(c.hull_spectral_radius);
  out.put(c.extrapolation_margin);
  out.put(c.margin_refused);
  out.put(c.uncovered);
  out.put(c.spectral_radius_mean);
  out.put(c.stability_probability);
  out.put(c.objective_mean);
  out.put(c.objective_sd);
  out.put(c.stability_draws_evaluated);
  out.put(c.objective_draws);
  out.put(static_cast<std::uint64_t>(c.draw_stable.size()));
  for (const bool stable : c.draw_stable) out.put(stable);
  out.put(c.interpolated);
}

void get(ByteReader& in, GammaCandidate& c) {
  in.get(c.point);
  in.get(c.gamma_rad);
  in.get(c.reason);
  in.get(c.has_q);
  get_vector(in, c.q);
  in.get(c.branch);
  in.get(c.manipulability);
  in.get(c.spectral_radius);
  in.get(c.stable);
  in.get(c.response);
  in.get(c.has_response);
  in.get(c.objective);
  in.get(c.stiffness_n_per_m);
  in.get(c.frequency_hz);
  in.get(c.detail);
  in.get(c.map_nearest_sample_distance_rad);
  in.get(c.map_relative_sd);
  in.get(c.extrapolated);
  in.get(c.sample_box_excess_rad);
  in.get(c.outside_sample_box);
  in.get(c.map_modes_missing);
  in.get(c.sample_hull_distance_rad);
  in.get(c.hull_spectral_radius);
  in.get(c.extrapolation_margin);
  in.get(c.margin_refused);
  in.get(c.uncovered);
  in.get(c.spectral_radius_mean);
  in.get(c.stability_probability);
  in.get(c.objective_mean);
  in.get(c.objective_sd);
  in.get(c.stability_draws_evaluated);
  in.get(c.objective_draws);
  std::uint64_t draws = 0;
  in.get(draws);
  c.draw_stable.clear();
  for (std::uint64_t d = 0; d < draws && in.ok(); ++d) {
    bool stable = false;
    in.get(stable);
    c.draw_stable.push_back(stable);
  }
  in.get(c.interpolated);
}

void put(ByteWriter& out, const GammaPlan& plan) {
  out.put(plan.success);
  out.put(plan.cancelled);
  out.put(plan.partial);
  out.put(plan.message);
  put_list(out, plan.gammas_rad);
  out.put(static_cast<std::uint64_t>(plan.candidates.size()));
  for (const auto& row : plan.candidates) put_list(out, row);
  put_list(out, plan.points);
  out.put(plan.total_cost);
  out.put(plan.threads);
  out.put(plan.ranks);
  out.put(plan.seconds);
  out.put(plan.provenance.robot_name);
  out.put(plan.provenance.robot_fingerprint);
  out.put(plan.provenance.robot_toml);
  out.put(plan.provenance.feed_m_per_s);
  put_list(out, plan.path);
  put_list(out, plan.notes);
  out.put(plan.extrapolated_nodes);
  out.put(plan.uncertainty);
  out.put(plan.low_probability_nodes);
  out.put(plan.outside_sample_box_nodes);
  out.put(plan.missing_mode_nodes);
  out.put(plan.capped_probability_nodes);
  out.put(plan.outside_sample_hull_nodes);
  out.put(plan.margin_nodes);
  out.put(plan.margin_refused_nodes);
  out.put(plan.low_confidence_points);
  out.put(plan.sweep);
}

void get(ByteReader& in, GammaPlan& plan) {
  in.get(plan.success);
  in.get(plan.cancelled);
  in.get(plan.partial);
  in.get(plan.message);
  get_list(in, plan.gammas_rad);
  std::uint64_t rows = 0;
  in.get(rows);
  plan.candidates.clear();
  for (std::uint64_t p = 0; p < rows && in.ok(); ++p) get_list(in, plan.candidates.emplace_back());
  get_list(in, plan.points);
  in.get(plan.total_cost);
  in.get(plan.threads);
  in.get(plan.ranks);
  in.get(plan.seconds);
  in.get(plan.provenance.robot_name);
  in.get(plan.provenance.robot_fingerprint);
  in.get(plan.provenance.robot_toml);
  in.get(plan.provenance.feed_m_per_s);
  get_list(in, plan.path);
  get_list(in, plan.notes);
  in.get(plan.extrapolated_nodes);
  in.get(plan.uncertainty);
  in.get(plan.low_probability_nodes);
  in.get(plan.outside_sample_box_nodes);
  in.get(plan.missing_mode_nodes);
  in.get(plan.capped_probability_nodes);
  in.get(plan.outside_sample_hull_nodes);
  in.get(plan.margin_nodes);
  in.get(plan.margin_refused_nodes);
  in.get(plan.low_confidence_points);
  in.get(plan.sweep);
}

void put(ByteWriter& out, const PlacementOutcome& o) {
  out.put(o.placement);
  out.put_doubles(o.workpiece.matrix().data(), 16);
  out.put(o.success);
  out.put(o.message);
  out.put(o.objective_total);
  out.put(o.total_cost);
  out.put(o.worst_spectral_radius);
  out.put(o.stability_margin);
  out.put(o.feasible_fraction);
  out.put(o.planned_points);
  out.put(o.extrapolated_nodes);
  out.put(o.removed);
  out.put(o.main_constraint);
  out.put(o.seconds);
  out.put(o.rank);
}

void get(ByteReader& in, PlacementOutcome& o) {
  in.get(o.placement);
  in.get_doubles(o.workpiece.matrix().data(), 16);
  in.get(o.success);
  in.get(o.message);
  in.get(o.objective_total);
  in.get(o.total_cost);
  in.get(o.worst_spectral_radius);
  in.get(o.stability_margin);
  in.get(o.feasible_fraction);
  in.get(o.planned_points);
  in.get(o.extrapolated_nodes);
  in.get(o.removed);
  in.get(o.main_constraint);
  in.get(o.seconds);
  in.get(o.rank);
}

}  // namespace redmill::planner
