#include "planner/internal/path_shortcuts.hpp"

#include <algorithm>
#include <cmath>

namespace redmill::planner {
namespace {

double lerp(double a, double b, double t) { return a + t * (b - a); }

// |a - b| <= tolerance max(|a|, |b|); two NaN agree (a wall neither cut leaves).
bool close_relative(double a, double b, double tolerance) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  return std::abs(a - b) <= tolerance * std::max(std::abs(a), std::abs(b));
}

stability::Roughness lerp(const stability::Roughness& a, const stability::Roughness& b, double t) {
  stability::Roughness r = a;
  r.ra_m = lerp(a.ra_m, b.ra_m, t);
  r.rq_m = lerp(a.rq_m, b.rq_m, t);
  r.rz_m = lerp(a.rz_m, b.rz_m, t);
  r.rt_m = lerp(a.rt_m, b.rt_m, t);
  r.rp_m = lerp(a.rp_m, b.rp_m, t);
  r.rv_m = lerp(a.rv_m, b.rv_m, t);
  r.evaluation_length_m = lerp(a.evaluation_length_m, b.evaluation_length_m, t);
  return r;
}

int best_gamma(const std::vector<GammaCandidate>& row) {
  int best = -1;
  for (int g = 0; g < static_cast<int>(row.size()); ++g) {
    if (!row[g].feasible()) continue;
    if (best < 0 || row[g].objective < row[best].objective ||
        (row[g].objective == row[best].objective &&
         std::abs(row[g].gamma_rad) < std::abs(row[best].gamma_rad))) {
      best = g;
    }
  }
  return best;
}

bool nodes_agree(const GammaCandidate& a, const GammaCandidate& b,
                 const GammaSearchOptions& options) {
  if (a.reason != b.reason) return false;
  if (!has_dynamics(a) || !has_dynamics(b)) return has_dynamics(a) == has_dynamics(b);
  const double rho_tolerance = options.adaptive_rho_tolerance;
  if (std::abs(a.spectral_radius - b.spectral_radius) > rho_tolerance) return false;
  // Never across (or close to) the stability limit.
  if (std::abs(a.spectral_radius - 1.0) <= rho_tolerance ||
      std::abs(b.spectral_radius - 1.0) <= rho_tolerance) {
    return false;
  }
  if (a.reason != Constraint::kOk) return true;  // both unstable
  const auto& ra = a.response;
  const auto& rb = b.response;
  const double tolerance = options.adaptive_dri_tolerance;
  return close_relative(a.objective, b.objective, tolerance) &&
         close_relative(ra.dri, rb.dri, tolerance) && ra.up_machined == rb.up_machined &&
         ra.down_machined == rb.down_machined && ra.harmonics_dropped == rb.harmonics_dropped &&
         std::isnan(ra.sle_up_um) == std::isnan(rb.sle_up_um) &&
         std::isnan(ra.sle_down_um) == std::isnan(rb.sle_down_um);
}

}  // namespace

bool has_dynamics(const GammaCandidate& node) {
  return (node.reason == Constraint::kOk && node.has_response) ||
         node.reason == Constraint::kUnstable;
}

bool rows_agree(const std::vector<GammaCandidate>& a, const std::vector<GammaCandidate>& b,
                const GammaSearchOptions& options) {
  if (a.size() != b.size() || best_gamma(a) != best_gamma(b)) return false;
  for (std::size_t g = 0; g < a.size(); ++g) {
    if (!nodes_agree(a[g], b[g], options)) return false;
  }
  return true;
}

void interpolate_dynamics(const GammaCandidate& a, const GammaCandidate& b, double t,
                          Objective objective, GammaCandidate& node) {
  node.interpolated = true;
  node.spectral_radius = lerp(a.spectral_radius, b.spectral_radius, t);
  node.stable = a.stable;
  // Drawn ends (a GP map): the node's probability is the lower of its ends' (conservative).
  if (std::isfinite(a.stability_probability) && std::isfinite(b.stability_probability)) {
    node.spectral_radius_mean = lerp(a.spectral_radius_mean, b.spectral_radius_mean, t);
    node.stability_probability = std::min(a.stability_probability, b.stability_probability);
  }
  if (a.reason == Constraint::kUnstable) {
    node.reason = Constraint::kUnstable;
    return;
  }
  const auto& ra = a.response;
  const auto& rb = b.response;
  ResponseMetrics r = ra;
  r.dri_um = lerp(ra.dri_um, rb.dri_um, t);
  r.dri_literal = lerp(ra.dri_literal, rb.dri_literal, t);
  r.dri = lerp(ra.dri, rb.dri, t);
  r.sle_up_um = lerp(ra.sle_up_um, rb.sle_up_um, t);
  r.sle_down_um = lerp(ra.sle_down_um, rb.sle_down_um, t);
  r.ra_um = lerp(ra.ra_um, rb.ra_um, t);
  r.rq_um = lerp(ra.rq_um, rb.rq_um, t);
  r.rz_um = lerp(ra.rz_um, rb.rz_um, t);
  r.rt_um = lerp(ra.rt_um, rb.rt_um, t);
  r.up = lerp(ra.up, rb.up, t);
  r.down = lerp(ra.down, rb.down, t);
  for (int i = 0; i < 2; ++i)
    r.mean_deflection_um[i] = lerp(ra.mean_deflection_um[i], rb.mean_deflection_um[i], t);
  node.response = r;
  node.has_response = true;
  node.objective = objective_value(objective, r);
  if (!std::isfinite(node.objective)) {
    node.reason = Constraint::kResponse;
    node.detail = "objective is not finite";
  }
}

}  // namespace redmill::planner
