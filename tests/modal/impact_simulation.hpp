#pragma once
// Test-side simulation of hammer hits on a modal system, computed in closed form (no FFT):
// a smooth force pulse (sin^8, below) and the exact
// response x^(q)(t) of H(s) = sum_r A_r / (s - s_r) + conj(A_r) / (s - conj(s_r)), sampled.
#include <cmath>
#include <complex>
#include <vector>

#include <Eigen/Core>

#include "modal/campaign.hpp"

namespace redmill::testing {

struct ModalSystem {
  std::vector<std::complex<double>> residues;  // A_r, m/(N s)
  std::vector<std::complex<double>> poles;     // s_r (upper half plane)

  // Driving-point mode of modal mass m: A = 1 / (2 i m omega_d).
  void add_mode(double f_hz, double zeta, double mass_kg) {
    const double wn = 2.0 * M_PI * f_hz;
    const double wd = wn * std::sqrt(1.0 - zeta * zeta);
    poles.emplace_back(-zeta * wn, wd);
    residues.push_back(1.0 / (std::complex<double>(0.0, 2.0 * mass_kg * wd)));
  }
  // Receptance at s (s = i omega on the frequency axis), poles shifted by -sigma.
  std::complex<double> receptance(std::complex<double> s, double sigma = 0.0) const {
    std::complex<double> h = 0.0;
    for (std::size_t r = 0; r < poles.size(); ++r) {
      const auto p = poles[r] - sigma;
      h += residues[r] / (s - p) + std::conj(residues[r]) / (s - std::conj(p));
    }
    return h;
  }
};

struct Pulse {
  double start_s = 0.01;
  double width_s = 0.004;
  double peak_n = 100.0;
};

// f(t) = P sin^8(pi (t - t0) / T) on [t0, t0 + T]: smooth to the 7th derivative, so its spectrum
// falls as f^-9 and aliasing is far below the test tolerances. As a cosine sum:
// sin^8 x = (35 - 56 cos 2x + 28 cos 4x - 8 cos 6x + cos 8x) / 128.
inline constexpr double kPulseCosines[5] = {35.0 / 128, -56.0 / 128, 28.0 / 128, -8.0 / 128,
                                            1.0 / 128};

inline double pulse_force(const Pulse& p, double t) {
  if (t < p.start_s || t > p.start_s + p.width_s) return 0.0;
  const double omega = 2.0 * M_PI / p.width_s;
  double f = 0.0;
  for (int k = 0; k < 5; ++k) f += kPulseCosines[k] * std::cos(k * omega * (t - p.start_s));
  return p.peak_n * f;
}

inline double pulse_force_derivative(const Pulse& p, double t) {
  if (t < p.start_s || t > p.start_s + p.width_s) return 0.0;
  const double omega = 2.0 * M_PI / p.width_s;
  double f = 0.0;
  for (int k = 1; k < 5; ++k) {
    f -= kPulseCosines[k] * k * omega * std::sin(k * omega * (t - p.start_s));
  }
  return p.peak_n * f;
}

// Derivative order q of the response: 0 displacement, 1 velocity, 2 acceleration.
inline double pulse_response(const ModalSystem& system, const Pulse& p, double t, int q) {
  if (t <= p.start_s) return 0.0;
  const double omega = 2.0 * M_PI / p.width_s;
  const double u = std::min(t, p.start_s + p.width_s) - p.start_s;
  double x = 0.0;
  for (std::size_t r = 0; r < system.poles.size(); ++r) {
    const auto s = system.poles[r];
    // Convolution of e^{s t} with c e^{e (t - t0)} over the pulse, in closed form.
    std::complex<double> integral = 0.0;
    for (int k = 0; k < 5; ++k) {
      for (int sign : {1, -1}) {
        if (k == 0 && sign < 0) continue;
        const std::complex<double> c = k == 0 ? kPulseCosines[0] : 0.5 * kPulseCosines[k];
        const std::complex<double> e(0.0, sign * k * omega);
        integral += c * std::exp(s * (t - p.start_s)) * (std::exp((e - s) * u) - 1.0) / (e - s);
      }
    }
    x += 2.0 * std::real(system.residues[r] * std::pow(s, q) * integral) * p.peak_n;
  }
  // Impulse-response initial values h^(j)(0) = sum 2 Re(A s^j) times force derivatives.
  for (int j = 0; j < q; ++j) {
    double h0 = 0.0;
    for (std::size_t r = 0; r < system.poles.size(); ++r) {
      h0 += 2.0 * std::real(system.residues[r] * std::pow(system.poles[r], j));
    }
    const int order = q - 1 - j;  // derivative of f multiplying h^(j)(0)
    x += h0 * (order == 0 ? pulse_force(p, t) : pulse_force_derivative(p, t));
  }
  return x;
}

// One record of n samples at fs of the given pulses (several: a double hit).
inline ImpactRecord simulate_hit(const ModalSystem& system, const std::vector<Pulse>& pulses,
                                 double fs, int n, ResponseQuantity quantity) {
  ImpactRecord r;
  r.sample_rate_hz = fs;
  r.response_quantity = quantity;
  r.force = Eigen::VectorXd::Zero(n);
  r.response = Eigen::VectorXd::Zero(n);
  const int q = quantity == ResponseQuantity::kDisplacement ? 0
                : quantity == ResponseQuantity::kVelocity   ? 1
                                                            : 2;
  for (int k = 0; k < n; ++k) {
    const double t = k / fs;
    for (const auto& p : pulses) {
      r.force[k] += pulse_force(p, t);
      r.response[k] += pulse_response(system, p, t, q);
    }
  }
  return r;
}

inline ModalSystem sdof_system() {
  ModalSystem s;
  s.add_mode(250.0, 0.03, 1.5);
  return s;
}

inline ModalSystem two_dof_system() {
  ModalSystem s;
  s.add_mode(180.0, 0.02, 2.0);
  s.add_mode(420.0, 0.03, 1.2);
  return s;
}

}  // namespace redmill::testing
