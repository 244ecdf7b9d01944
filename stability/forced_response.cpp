#include "stability/forced_response.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <mutex>
#include <numbers>
#include <string>
#include <type_traits>

#include "modal/constants.hpp"
#include "modal/internal/check.hpp"

namespace redmill::stability {
namespace {
using Complex = std::complex<double>;

// FFTW's planner is not thread-safe: plans are made under one lock.
std::mutex& planner_mutex() {
  static std::mutex mutex;
  return mutex;
}

// (1 / 2 pi) * integral over [a, b] of exp(i m u) du.
Complex arc_integral(int m, double a, double b) {
  if (m == 0) return {(b - a) / kTwoPi, 0.0};
  const Complex im(0.0, static_cast<double>(m));
  return (std::exp(im * b) - std::exp(im * a)) / (kTwoPi * im);
}

// Receptance from a sampled FRF value of any form at omega (> 0).
Complex to_receptance(Complex value, FrfForm form, double omega) {
  switch (form) {
    case FrfForm::kReceptance:
      return value;
    case FrfForm::kMobility:
      return value / Complex(0.0, omega);
    case FrfForm::kAccelerance:
      return value / (-omega * omega);
  }
  return value;
}

Expected<void> check_frf(const Frf& frf, const char* name) {
  const auto n = frf.f_hz.size();
  if (n == 0) return {};
  if (frf.values.size() != n) {
    return fail(std::string(name) + ": " + std::to_string(frf.values.size()) + " values for " +
                std::to_string(n) + " frequencies");
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!std::isfinite(frf.f_hz[i]) || frf.f_hz[i] < 0.0 ||
        (i > 0 && frf.f_hz[i] <= frf.f_hz[i - 1])) {
      return fail(std::string(name) + ": f_hz[" + std::to_string(i) + "] = " +
                  std::to_string(frf.f_hz[i]) + ": frequencies must be >= 0 and increasing");
    }
    if (!std::isfinite(frf.values[i].real()) || !std::isfinite(frf.values[i].imag())) {
      return fail(std::string(name) + ": value at f_hz = " + std::to_string(frf.f_hz[i]) +
                  " is not finite");
    }
  }
  if (frf.form != FrfForm::kReceptance && frf.f_hz[0] == 0.0) {
    return fail(std::string(name) +
                ": a mobility or accelerance FRF cannot start at 0 Hz (no static receptance)");
  }
  return {};
}

}  // namespace

std::vector<double> tooth_radius_offsets(const Runout& runout, int teeth) {
  std::vector<double> offsets(static_cast<std::size_t>(std::max(teeth, 0)), 0.0);
  for (int j = 0; j < teeth; ++j) {
    double d = runout.eccentricity_m * std::cos(kTwoPi * j / teeth - runout.phase_rad);
    if (static_cast<std::size_t>(j) < runout.radius_offsets_m.size())
      d += runout.radius_offsets_m[j];
    offsets[j] = d;
  }
  return offsets;
}

bool has_runout(const Runout& runout, int teeth) {
  for (double d : tooth_radius_offsets(runout, teeth)) {
    if (d != 0.0) return true;
  }
  return false;
}

Eigen::Vector2d stationary_force_with_runout(const MillingJob& job,
                                             const std::vector<double>& radius_offsets_m,
                                             double t_s) {
  const int n = job.tool.teeth;
  const Engagement arc = engagement(job.cut.milling, job.cut.radial_immersion);
  const double kt = job.coefficients.kt_n_per_m2;
  const double kr = job.coefficients.kr_n_per_m2;
  const double fz = job.cut.feed_per_tooth_m;
  const int slices = std::max(1, job.axial_slices);
  const double lag_per_m = 2.0 * std::tan(job.tool.helix_rad) / job.tool.diameter_m;
  auto offset = [&](int j) {
    const int k = ((j % n) + n) % n;
    return static_cast<std::size_t>(k) < radius_offsets_m.size() ? radius_offsets_m[k] : 0.0;
  };
  Eigen::Vector2d f = Eigen::Vector2d::Zero();
  for (int s = 0; s < slices; ++s) {
    const double z = job.cut.axial_depth_m * (s + 0.5) / slices;
    for (int j = 0; j < n; ++j) {
      const double phi = tooth_angle_rad(job, j, t_s) - z * lag_per_m;
      if (!in_cut(arc, phi)) continue;
      const double sn = std::sin(phi);
      const double cs = std::cos(phi);
      double chip = fz * sn + offset(j) - offset(j - 1);
      for (int m = 2; m <= n; ++m) chip = std::min(chip, m * fz * sn + offset(j) - offset(j - m));
      if (!(chip > 0.0)) continue;
      f.x() -= chip * (kt * cs + kr * sn);
      f.y() -= chip * (-kt * sn + kr * cs);
    }
  }
  return job.cut.axial_depth_m * f / slices;
}

Expected<void> check(const ForcedResponseOptions& options) {
  // The FFT length is samples_per_tooth_period x tooth periods; 65 536 samples per period is
  // already 1 MB of state per period.
  if (options.samples_per_tooth_period < 8 || options.samples_per_tooth_period > 65536) {
    return fail("forced_response.samples_per_tooth_period = " +
                std::to_string(options.samples_per_tooth_period) + ": must lie in [8, 65536]");
  }
  if (options.harmonics < 0 || options.harmonics > options.samples_per_tooth_period / 2 - 1) {
    return fail("forced_response.harmonics = " + std::to_string(options.harmonics) +
                ": must lie in [0, samples_per_tooth_period / 2 - 1] (0 = all)");
  }
  if (options.force_oversampling < 1) {
    return fail("forced_response.force_oversampling = " +
                std::to_string(options.force_oversampling) + ": must be >= 1");
  }
  for (double d : options.runout.radius_offsets_m) {
    if (!std::isfinite(d)) return fail("runout.radius_offsets_mm: values must be finite");
  }
  if (!std::isfinite(options.runout.eccentricity_m) || !std::isfinite(options.runout.phase_rad)) {
    return fail("runout.eccentricity_mm / phase_deg: must be finite");
  }
  return {};
}

// ---------------------------------------------------------------------------------------------
// SteadyState

Eigen::Vector2d SteadyState::mean_force_n() const { return force_harmonics_n.col(0).real(); }

Eigen::Vector2d SteadyState::mean_displacement_m() const {
  return displacement_harmonics_m.col(0).real();
}

void SteadyState::state_at(double t_s, Eigen::Vector2d& x, Eigen::Vector2d& v) const {
  const int m = samples();
  const double h = period_s / m;
  double u = std::fmod(t_s / h, static_cast<double>(m));
  if (u < 0.0) u += m;
  int i = static_cast<int>(u);
  if (i >= m) i = m - 1;
  const double s = u - i;
  const int i1 = (i + 1 == m) ? 0 : i + 1;
  const double s2 = s * s;
  const double s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1;
  const double h10 = s3 - 2 * s2 + s;
  const double h01 = -2 * s3 + 3 * s2;
  const double h11 = s3 - s2;
  const auto p0 = displacement_m.col(i);
  const auto p1 = displacement_m.col(i1);
  const auto v0 = velocity_m_per_s.col(i);
  const auto v1 = velocity_m_per_s.col(i1);
  x = h00 * p0 + h10 * h * v0 + h01 * p1 + h11 * h * v1;
  const double d00 = (6 * s2 - 6 * s) / h;
  const double d10 = 3 * s2 - 4 * s + 1;
  const double d01 = (-6 * s2 + 6 * s) / h;
  const double d11 = 3 * s2 - 2 * s;
  v = d00 * p0 + d10 * v0 + d01 * p1 + d11 * v1;
}

Eigen::Vector2d SteadyState::displacement_at(double t_s) const {
  Eigen::Vector2d x, v;
  state_at(t_s, x, v);
  return x;
}

Eigen::Vector2d SteadyState::displacement_from_harmonics(double t_s) const {
  Eigen::Vector2d x = displacement_harmonics_m.col(0).real();
  for (Eigen::Index k = 1; k < displacement_harmonics_m.cols(); ++k) {
    const Complex e = std::exp(Complex(0.0, base_omega * static_cast<double>(k) * t_s));
    x.x() += 2.0 * (displacement_harmonics_m(0, k) * e).real();
    x.y() += 2.0 * (displacement_harmonics_m(1, k) * e).real();
  }
  return x;
}

// ---------------------------------------------------------------------------------------------
// Workspace: FFTW plans and aligned buffers for one (force length, output length).

struct ForcedResponseWorkspace::Impl {
  int force_n = 0;
  int out_n = 0;
  double* force_in = nullptr;
  fftw_complex* force_out = nullptr;
  fftw_plan force_plan = nullptr;
  fftw_complex* synth_in = nullptr;
  double* synth_out = nullptr;
  fftw_plan synth_plan = nullptr;
  std::vector<double> radius_offsets;

  ~Impl() { release(); }

  void release() {
    std::lock_guard<std::mutex> lock(planner_mutex());
    if (force_plan) fftw_destroy_plan(force_plan);
    if (synth_plan) fftw_destroy_plan(synth_plan);
    fftw_free(force_in);
    fftw_free(force_out);
    fftw_free(synth_in);
    fftw_free(synth_out);
    force_plan = synth_plan = nullptr;
    force_in = synth_out = nullptr;
    force_out = synth_in = nullptr;
    force_n = out_n = 0;
  }

  void ensure(int force_length, int out_length) {
    if (force_length == force_n && out_length == out_n) return;
    release();
    std::lock_guard<std::mutex> lock(planner_mutex());
    force_n = force_length;
    out_n = out_length;
    force_in = fftw_alloc_real(static_cast<std::size_t>(force_n));
    force_out = fftw_alloc_complex(static_cast<std::size_t>(force_n / 2 + 1));
    force_plan = fftw_plan_dft_r2c_1d(force_n, force_in, force_out, FFTW_ESTIMATE);
    synth_in = fftw_alloc_complex(static_cast<std::size_t>(out_n / 2 + 1));
    synth_out = fftw_alloc_real(static_cast<std::size_t>(out_n));
    synth_plan = fftw_plan_dft_c2r_1d(out_n, synth_in, synth_out, FFTW_ESTIMATE);
    REDMILL_CHECK(force_plan && synth_plan, "FFTW plan creation failed");
  }

  // out(i) = X_0 + 2 Re sum_{k=1}^{K} X_k exp(2 pi i k i / n), K < n / 2.
  template <class Row>
  void synthesize(const Eigen::Matrix2Xcd& harmonics, int row, Complex factor_per_k, Row out) {
    const int bins = out_n / 2 + 1;
    for (int k = 0; k < bins; ++k) {
      Complex value(0.0, 0.0);
      if (k < harmonics.cols()) {
        value = harmonics(row, k);
        if (factor_per_k != Complex(1.0, 0.0)) value *= factor_per_k * static_cast<double>(k);
      }
      synth_in[k][0] = value.real();
      synth_in[k][1] = value.imag();
    }
    fftw_execute(synth_plan);
    for (int i = 0; i < out_n; ++i) out(i) = synth_out[i];
  }
};

ForcedResponseWorkspace::ForcedResponseWorkspace() : impl_(std::make_unique<Impl>()) {}
ForcedResponseWorkspace::~ForcedResponseWorkspace() = default;
ForcedResponseWorkspace::ForcedResponseWorkspace(ForcedResponseWorkspace&&) noexcept = default;
ForcedResponseWorkspace& ForcedResponseWorkspace::operator=(ForcedResponseWorkspace&&) noexcept =
    default;

// ---------------------------------------------------------------------------------------------

Eigen::Matrix2Xcd stationary_force_harmonics(const MillingJob& job, int harmonics) {
  const int n = job.tool.teeth;
  const Engagement arc = engagement(job.cut.milling, job.cut.radial_immersion);
  const double a = arc.entry_rad;
  const double b = arc.exit_rad;
  const double kt = job.coefficients.kt_n_per_m2;
  const double kr = job.coefficients.kr_n_per_m2;
  const double scale = -job.cut.axial_depth_m * job.cut.feed_per_tooth_m * n;
  const int slices = std::max(1, job.axial_slices);
  const double lag_per_m = 2.0 * std::tan(job.tool.helix_rad) / job.tool.diameter_m;
  Eigen::Matrix2Xcd f(2, harmonics + 1);
  for (int k = 0; k <= harmonics; ++k) {
    const int m = k * n;
    const Complex jp = arc_integral(2 - m, a, b);
    const Complex jm = arc_integral(-2 - m, a, b);
    const Complex sc = (jp - jm) / Complex(0.0, 4.0);                   // sin cos
    const Complex ss = arc_integral(-m, a, b) / 2.0 - (jp + jm) / 4.0;  // sin^2
    Complex helix(0.0, 0.0);
    for (int s = 0; s < slices; ++s) {
      const double lag = job.cut.axial_depth_m * (s + 0.5) / slices * lag_per_m;
      helix += std::exp(Complex(0.0, -static_cast<double>(m) * lag));
    }
    helix /= static_cast<double>(slices);
    f(0, k) = scale * helix * (kt * sc + kr * ss);
    f(1, k) = scale * helix * (-kt * ss + kr * sc);
  }
  return f;
}

std::complex<double> modal_receptance(const std::vector<Mode>& modes, double omega) {
  Complex h(0.0, 0.0);
  for (const Mode& mode : modes) {
    const double wn = kTwoPi * mode.natural_frequency_hz;
    const double m =
        mode.modal_mass_kg > 0.0 ? mode.modal_mass_kg : mode.stiffness_n_per_m / (wn * wn);
    const double k = mode.stiffness_n_per_m > 0.0 ? mode.stiffness_n_per_m : m * wn * wn;
    const double c = 2.0 * mode.damping_ratio * std::sqrt(k * m);
    h += 1.0 / Complex(k - m * omega * omega, c * omega);
  }
  return h;
}

Frf receptance_of(const Frf& frf) {
  if (frf.form == FrfForm::kReceptance) return frf;
  const Eigen::Index first = frf.f_hz.size() > 0 && frf.f_hz[0] == 0.0 ? 1 : 0;
  const Eigen::Index n = std::max<Eigen::Index>(0, frf.f_hz.size() - first);
  Frf out = frf;
  out.form = FrfForm::kReceptance;
  out.f_hz = frf.f_hz.segment(first, n);
  out.values.resize(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    out.values[k] = to_receptance(frf.values[first + k], frf.form, kTwoPi * out.f_hz[k]);
  }
  if (frf.coherence.size() == frf.f_hz.size()) out.coherence = frf.coherence.segment(first, n);
  return out;
}

std::complex<double> interpolate_receptance(const Frf& frf, double f_hz, bool* inside) {
  const auto n = frf.f_hz.size();
  if (inside) *inside = true;
  if (n == 0) return {0.0, 0.0};
  if (f_hz <= frf.f_hz[0]) {
    return to_receptance(frf.values[0], frf.form, kTwoPi * frf.f_hz[0]);
  }
  if (f_hz > frf.f_hz[n - 1]) {
    if (inside) *inside = false;
    return {0.0, 0.0};
  }
  const double* begin = frf.f_hz.data();
  const auto upper = std::upper_bound(begin, begin + n, f_hz) - begin;
  const auto hi = std::min<Eigen::Index>(upper, n - 1);
  const auto lo = hi - 1;
  const double w = (f_hz - frf.f_hz[lo]) / (frf.f_hz[hi] - frf.f_hz[lo]);
  const Complex value = (1.0 - w) * frf.values[lo] + w * frf.values[hi];
  return to_receptance(value, frf.form, kTwoPi * f_hz);
}

namespace {

// The shared path: force harmonics, then X_k = H(k w) F_k via `receptance(direction, omega,
// &inside)` (or, with `coupled`, the full in-plane receptance matrix of modes with oblique
// shapes), then synthesis of x and v.
// `matrix(omega, &inside)` instead of `receptance` gives the full 2 x 2 receptance (sampled FRFs
// with cross terms).
template <class Receptance, class Matrix = std::nullptr_t>
Expected<void> solve(const MillingJob& job, const ForcedResponseOptions& options,
                     ForcedResponseWorkspace& workspace, SteadyState& out,
                     const Receptance& receptance, const PlanarModes* coupled = nullptr,
                     const Matrix& matrix = nullptr) {
  auto& ws = workspace.impl();
  const int n = job.tool.teeth;
  ws.radius_offsets = tooth_radius_offsets(options.runout, n);
  const bool runout = has_runout(options.runout, n);
  const int periods = runout ? n : 1;
  const int m = options.samples_per_tooth_period * periods;
  const int per_tooth =
      options.harmonics > 0 ? options.harmonics : options.samples_per_tooth_period / 2 - 1;
  const int harmonics = runout ? per_tooth * n + (n - 1) : per_tooth;
  const int kept = std::min(harmonics, m / 2 - 1);
  const bool exact = options.exact_force_harmonics && !runout;
  const int force_n = m * options.force_oversampling;
  ws.ensure(force_n, m);

  out.tooth_period_s = tooth_period_s(job);
  out.tooth_periods = periods;
  out.period_s = out.tooth_period_s * periods;
  out.base_omega = kTwoPi / out.period_s;
  out.force_harmonics_n.resize(2, kept + 1);
  out.displacement_harmonics_m.resize(2, kept + 1);
  out.displacement_m.resize(2, m);
  out.velocity_m_per_s.resize(2, m);
  out.harmonics_dropped = 0;

  if (exact) {
    out.force_harmonics_n = stationary_force_harmonics(job, kept);
  } else {
    Eigen::Matrix2Xd samples(2, force_n);
    for (int i = 0; i < force_n; ++i) {
      samples.col(i) =
          stationary_force_with_runout(job, ws.radius_offsets, out.period_s * i / force_n);
    }
    for (int row = 0; row < 2; ++row) {
      for (int i = 0; i < force_n; ++i) ws.force_in[i] = samples(row, i);
      fftw_execute(ws.force_plan);
      for (int k = 0; k <= kept; ++k) {
        out.force_harmonics_n(row, k) =
            Complex(ws.force_out[k][0], ws.force_out[k][1]) / static_cast<double>(force_n);
      }
    }
  }

  for (int k = 0; k <= kept; ++k) {
    const double omega = out.base_omega * k;
    if (coupled != nullptr) {
      out.displacement_harmonics_m.col(k) =
          planar_receptance(*coupled, omega) * out.force_harmonics_n.col(k);
      continue;
    }
    if constexpr (!std::is_same_v<Matrix, std::nullptr_t>) {
      bool inside = true;
      const Eigen::Matrix2cd h = matrix(omega, &inside);
      if (!inside) ++out.harmonics_dropped;
      out.displacement_harmonics_m.col(k) = h * out.force_harmonics_n.col(k);
      continue;
    }
    bool dropped = false;
    for (int row = 0; row < 2; ++row) {
      bool inside = true;
      const Complex h = receptance(row, omega, &inside);
      dropped = dropped || !inside;
      out.displacement_harmonics_m(row, k) = h * out.force_harmonics_n(row, k);
    }
    if (dropped) ++out.harmonics_dropped;
  }

  const Complex velocity_factor(0.0, out.base_omega);
  for (int row = 0; row < 2; ++row) {
    ws.synthesize(out.displacement_harmonics_m, row, Complex(1.0, 0.0),
                  out.displacement_m.row(row));
    ws.synthesize(out.displacement_harmonics_m, row, velocity_factor,
                  out.velocity_m_per_s.row(row));
  }
  return {};
}

}  // namespace

Expected<void> forced_response(const MillingJob& job_in, const ForcedResponseOptions& options,
                               ForcedResponseWorkspace& workspace, SteadyState& out) {
  auto job = validated(job_in);
  if (!job) return tl::unexpected(job.error());
  if (auto ok = check(options); !ok) return ok;
  const auto diagonal = [&](int row, double omega, bool*) {
    return modal_receptance(row == 0 ? job->modes.x : job->modes.y, omega);
  };
  if (!job->modes.oriented.empty()) {
    // Oblique shapes couple x and y: X_k = G(k w) F_k with G = sum_r u_r u_r^T h_r.
    const PlanarModes planar = planar_modes(job->modes);
    return solve(*job, options, workspace, out, diagonal, &planar);
  }
  return solve(*job, options, workspace, out, diagonal);
}

Expected<SteadyState> forced_response(const MillingJob& job, const ForcedResponseOptions& options) {
  ForcedResponseWorkspace workspace;
  SteadyState out;
  if (auto ok = forced_response(job, options, workspace, out); !ok) {
    return tl::unexpected(ok.error());
  }
  return out;
}

Expected<void> forced_response(const MillingJob& job_in, const SampledToolTipFrf& frf,
                               const ForcedResponseOptions& options,
                               ForcedResponseWorkspace& workspace, SteadyState& out) {
  MillingJob stripped = job_in;
  stripped.modes = {};
  auto job = validated(stripped);
  if (!job) return tl::unexpected(job.error());
  if (auto ok = check(options); !ok) return ok;
  if (auto ok = check_frf(frf.xx, "frf.xx"); !ok) return ok;
  if (auto ok = check_frf(frf.yy, "frf.yy"); !ok) return ok;
  if (auto ok = check_frf(frf.xy, "frf.xy"); !ok) return ok;
  if (auto ok = check_frf(frf.yx, "frf.yx"); !ok) return ok;
  if (frf.has_cross_terms()) {
    const Frf& xy = frf.xy.f_hz.size() > 0 ? frf.xy : frf.yx;
    const Frf& yx = frf.yx.f_hz.size() > 0 ? frf.yx : frf.xy;
    const auto diagonal = [](int, double, bool*) { return Complex(0.0, 0.0); };
    return solve(*job, options, workspace, out, diagonal, nullptr, [&](double omega, bool* inside) {
      const double f = omega / kTwoPi;
      bool in[4] = {true, true, true, true};
      Eigen::Matrix2cd h;
      h(0, 0) = interpolate_receptance(frf.xx, f, &in[0]);
      h(0, 1) = interpolate_receptance(xy, f, &in[1]);
      h(1, 0) = interpolate_receptance(yx, f, &in[2]);
      h(1, 1) = interpolate_receptance(frf.yy, f, &in[3]);
      *inside = in[0] && in[1] && in[2] && in[3];
      return h;
    });
  }
  return solve(*job, options, workspace, out, [&](int row, double omega, bool* inside) {
    return interpolate_receptance(row == 0 ? frf.xx : frf.yy, omega / kTwoPi, inside);
  });
}

Expected<SteadyState> forced_response(const MillingJob& job, const SampledToolTipFrf& frf,
                                      const ForcedResponseOptions& options) {
  ForcedResponseWorkspace workspace;
  SteadyState out;
  if (auto ok = forced_response(job, frf, options, workspace, out); !ok) {
    return tl::unexpected(ok.error());
  }
  return out;
}

}  // namespace redmill::stability
