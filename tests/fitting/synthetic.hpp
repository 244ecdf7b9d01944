#pragma once
// Analytic FRFs of a sum of modes with known parameters, for the fitting tests.
#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <vector>

#include "modal/campaign.hpp"

namespace redmill::fitting::testing {

struct TrueMode {
  double f_hz;
  double zeta;
  double mass_kg;
};

inline const std::vector<TrueMode> kTwoModes = {{120.0, 0.02, 1.5}, {380.0, 0.035, 0.8}};

// Receptance sum_r 1 / (m_r (w_r^2 - w^2 + 2 i zeta_r w_r w)) times (iw)^p for the form, with an
// extra decay `extra_sigma` (1/s) added to every pole (what an exponential window does), on the
// grid f0 + k df, k < n. Gaussian noise of `noise_fraction` of the peak magnitude on re and im.
inline Frf make_frf(const std::vector<TrueMode>& modes, FrfForm form, double f0, double df, int n,
                    double noise_fraction = 0.0, unsigned seed = 1, double extra_sigma = 0.0) {
  Frf frf;
  frf.form = form;
  frf.f_hz.resize(n);
  frf.values.resize(n);
  const int p = form == FrfForm::kReceptance ? 0 : form == FrfForm::kMobility ? 1 : 2;
  for (int k = 0; k < n; ++k) {
    const double f = f0 + df * k;
    const double w = 2.0 * std::numbers::pi * f;
    const std::complex<double> iw(0.0, w);
    std::complex<double> h(0.0, 0.0);
    for (const auto& m : modes) {
      const double wn = 2.0 * std::numbers::pi * m.f_hz;
      const double wd = wn * std::sqrt(1.0 - m.zeta * m.zeta);
      const std::complex<double> s(-m.zeta * wn - extra_sigma, wd);
      const std::complex<double> a(0.0, -1.0 / (2.0 * m.mass_kg * wd));
      h += a / (iw - s) + std::conj(a) / (iw - std::conj(s));
    }
    // A windowed FRF samples the Laplace transform at sigma + iw (modal/frf_estimation.hpp).
    for (int q = 0; q < p; ++q) h *= iw + extra_sigma;
    frf.f_hz(k) = f;
    frf.values(k) = h;
  }
  if (noise_fraction > 0.0) {
    const double sd = noise_fraction * frf.values.cwiseAbs().maxCoeff();
    std::mt19937 rng(seed);
    std::normal_distribution<double> normal(0.0, sd);
    for (int k = 0; k < n; ++k) frf.values(k) += std::complex<double>(normal(rng), normal(rng));
  }
  return frf;
}

// The 2 x 2 receptance matrix H_pq = sum_r u_rp u_rq h_r(w) of modes with unit shapes u_r in the
// (x, y) plane at angles shape_rad[r] (h_r: make_frf of mode r alone), in the order xx, xy, yx,
// yy, with Gaussian noise of noise_fraction of each FRF's peak; directions set on each Frf.
inline std::vector<Frf> make_coupled_frfs(const std::vector<TrueMode>& modes,
                                          const std::vector<double>& shape_rad, double f0,
                                          double df, int n, double noise_fraction,
                                          unsigned seed = 1) {
  std::vector<Frf> out;
  std::mt19937 rng(seed);
  for (int p = 0; p < 2; ++p) {
    for (int q = 0; q < 2; ++q) {
      Frf frf = make_frf({modes.front()}, FrfForm::kReceptance, f0, df, n);
      frf.values.setZero();
      for (std::size_t r = 0; r < modes.size(); ++r) {
        const double u[2] = {std::cos(shape_rad[r]), std::sin(shape_rad[r])};
        frf.values += u[p] * u[q] * make_frf({modes[r]}, FrfForm::kReceptance, f0, df, n).values;
      }
      const double sd = noise_fraction * frf.values.cwiseAbs().maxCoeff();
      std::normal_distribution<double> normal(0.0, sd);
      for (int k = 0; k < n; ++k) frf.values(k) += std::complex<double>(normal(rng), normal(rng));
      frf.response_direction = p == 0 ? Direction::kX : Direction::kY;
      frf.excitation_direction = q == 0 ? Direction::kX : Direction::kY;
      out.push_back(frf);
    }
  }
  return out;
}

// The FRF sets the pole-sweep comparisons run on: one FRF, one FRF with an exponential window,
// and the coupled 2x2 set (shapes at 30 and 120 deg), `bins` bins of 0.5 Hz, 0.1 % noise.
struct SweepCase {
  const char* name;
  std::vector<Frf> frfs;
  double window_sigma = 0.0;  // the window's decay rate, 1/s
};

inline std::vector<SweepCase> sweep_cases(int bins) {
  std::vector<SweepCase> out;
  out.push_back({"one FRF", {make_frf(kTwoModes, FrfForm::kReceptance, 0.5, 0.5, bins, 1e-3, 3)}});
  out.push_back({"one FRF, window",
                 {make_frf(kTwoModes, FrfForm::kReceptance, 0.5, 0.5, bins, 1e-3, 4, 6.0)},
                 6.0});
  out.push_back(
      {"coupled 2x2",
       make_coupled_frfs(kTwoModes, {std::numbers::pi / 6.0, 2.0 * std::numbers::pi / 3.0}, 0.5,
                         0.5, bins, 1e-3, 5)});
  return out;
}

}  // namespace redmill::fitting::testing
