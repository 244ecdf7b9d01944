#include "fitting/campaign_processing.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>

namespace redmill::fitting {

Expected<void> CampaignProcessOptions::validate() const {
  if (auto ok = frf.validate(); !ok) return ok;
  if (auto ok = fit.validate(); !ok) return ok;
  if (threads < 1) return fail("threads " + std::to_string(threads) + " must be >= 1");
  return {};
}

std::string describe(const CampaignProcessOptions& options) {
  const auto& frf = options.frf;
  const auto& fit = options.fit;
  std::string near;
  for (double f : fit.selection.near_hz) near += (near.empty() ? "" : ",") + fmt::format("{:g}", f);
  return fmt::format(
      "estimator {}, force window {:g}, exponential window {:g}, {} bad hits, {} orders {}..{}, "
      "band {:g}..{:g} Hz, modes near {}",
      to_string(frf.estimator), frf.force_window_fraction, frf.exp_window_final_value,
      frf.reject_bad_hits ? "rejecting" : "keeping", to_string(fit.sweep.method),
      fit.sweep.min_order, fit.sweep.max_order, fit.band_lo_hz, fit.band_hi_hz,
      near.empty() ? std::string("(automatic)") : near + " Hz");
}

Expected<CampaignProcessSummary> process_campaign(Campaign& campaign,
                                                  const CampaignProcessOptions& options,
                                                  const ProgressCallback& progress) {
  if (auto ok = options.validate(); !ok) return fail(ok.error().message);
  const auto t0 = std::chrono::steady_clock::now();
  CampaignProcessSummary summary;

  // 1. FRFs and per-hit acceptance (campaign.frfs, campaign.hit_assessments).
  FrfOptions frf_options = options.frf;
  frf_options.form = FrfForm::kReceptance;
  const ProgressCallback frf_progress = [&](const Progress& p) {
    return report(progress, {"FRFs: " + p.stage, p.done, p.total});
  };
  auto frfs = estimate_campaign_frfs(campaign, frf_options, progress ? frf_progress : nullptr);
  if (!frfs) return fail(frfs.error().message);
  summary.frfs = *frfs;
  if (frfs->cancelled) {
    summary.cancelled = true;
    return summary;
  }

  // 2. Modes per posture and direction from the driving-point FRFs (independent fits, `threads`
  // workers); cross FRFs stay in campaign.frfs without a fit of their own.
  std::vector<std::size_t> driving;
  for (std::size_t i = 0; i < campaign.frfs.size(); ++i) {
    const Frf& f = campaign.frfs[i].frf;
    if (f.excitation_direction == f.response_direction) driving.push_back(i);
  }
  const std::size_t n = driving.size();
  std::vector<FitResult> results(n);
  std::atomic<std::size_t> next{0}, done{0};
  std::atomic<bool> stop{false};
  std::mutex progress_mutex;
  auto worker = [&] {
    for (std::size_t i; !stop && (i = next.fetch_add(1)) < n;) {
      const PostureFrf& pf = campaign.frfs[driving[i]];
      results[i] = fit_modes(pf.frf, options.fit);
      const std::size_t finished = ++done;
      std::lock_guard<std::mutex> lock(progress_mutex);
      if (!report(progress, {"modes: posture " + std::to_string(pf.posture_index) + " " +
                                 std::string(to_string(pf.frf.response_direction)),
                             finished, n})) {
        stop = true;
      }
    }
  };
  std::vector<std::thread> pool;
  const auto workers =
      std::min<std::size_t>(static_cast<std::size_t>(options.threads), std::max<std::size_t>(n, 1));
  for (std::size_t t = 0; t < workers; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (stop) {
    summary.cancelled = true;
    return summary;
  }

  // 3. The modes into the campaign.
  campaign.modes.clear();
  for (std::size_t i = 0; i < n; ++i) {
    const auto& pf = campaign.frfs[driving[i]];
    const auto& r = results[i];
    CampaignFitReport fit;
    fit.posture_index = pf.posture_index;
    fit.direction = pf.frf.response_direction;
    fit.summary = r.summary;
    if (r.summary.success && !r.modes.empty()) {
      PostureModes pm;
      pm.posture_index = pf.posture_index;
      pm.direction = pf.frf.response_direction;
      pm.modes = r.modes.front();
      for (const auto& m : pm.modes) fit.f_hz.push_back(m.natural_frequency_hz);
      campaign.modes.push_back(std::move(pm));
    } else {
      if (fit.summary.success) {
        fit.summary.success = false;
        fit.summary.message = "no modes";
      }
      summary.failures.push_back(fit);
    }
    summary.fits.push_back(std::move(fit));
  }
  summary.mode_sets = campaign.modes.size();

  // 4. Modes with shapes per posture from its in-plane FRF matrix (poly-reference), when the
  // posture has cross FRFs.
  campaign.oriented_modes.clear();
  std::vector<std::vector<std::size_t>> plane(campaign.postures.size());
  std::vector<bool> has_cross(campaign.postures.size(), false);
  for (std::size_t i = 0; i < campaign.frfs.size(); ++i) {
    const PostureFrf& pf = campaign.frfs[i];
    const Frf& f = pf.frf;
    if (pf.posture_index < 0 || static_cast<std::size_t>(pf.posture_index) >= plane.size()) {
      continue;
    }
    if (f.excitation_direction == Direction::kZ || f.response_direction == Direction::kZ) continue;
    plane[static_cast<std::size_t>(pf.posture_index)].push_back(i);
    if (f.excitation_direction != f.response_direction) {
      has_cross[static_cast<std::size_t>(pf.posture_index)] = true;
    }
  }
  std::vector<std::size_t> matrix_postures;
  for (std::size_t p = 0; p < plane.size(); ++p) {
    if (has_cross[p]) matrix_postures.push_back(p);
  }
  const std::size_t m = matrix_postures.size();
  std::vector<FitResult> matrix_results(m);
  next = 0;
  done = 0;
  auto matrix_worker = [&] {
    for (std::size_t i; !stop && (i = next.fetch_add(1)) < m;) {
      std::vector<Frf> frfs;
      for (std::size_t k : plane[matrix_postures[i]]) frfs.push_back(campaign.frfs[k].frf);
      matrix_results[i] = fit_modes(frfs, options.fit);
      const std::size_t finished = ++done;
      std::lock_guard<std::mutex> lock(progress_mutex);
      if (!report(progress,
                  {"shapes: posture " + std::to_string(matrix_postures[i]), finished, m})) {
        stop = true;
      }
    }
  };
  pool.clear();
  for (std::size_t t = 0; t < std::min<std::size_t>(static_cast<std::size_t>(options.threads),
                                                    std::max<std::size_t>(m, 1));
       ++t) {
    pool.emplace_back(matrix_worker);
  }
  for (auto& t : pool) t.join();
  if (stop) {
    summary.cancelled = true;
    return summary;
  }
  for (std::size_t i = 0; i < m; ++i) {
    const FitResult& r = matrix_results[i];
    CampaignFitReport fit;
    fit.posture_index = static_cast<int>(matrix_postures[i]);
    fit.summary = r.summary;
    PostureShapedModes set;
    set.posture_index = fit.posture_index;
    std::string why;
    if (!r.summary.success) why = r.summary.message;
    for (std::size_t k = 0; why.empty() && k < r.shapes.modes.size(); ++k) {
      const ModeShape& shape = r.shapes.modes[k];
      if (!shape.scaled) {
        why = fmt::format("mode {}: no driving point fixes the shape's scale", k);
        break;
      }
      ShapedMode mode;
      const Pole& pole = r.corrected_poles[k];
      mode.mode = mode_from_stiffness(pole.natural_frequency_hz(), pole.damping_ratio(),
                                      shape.stiffness_n_per_m);
      mode.shape = Eigen::Vector3d::Zero();
      for (std::size_t d = 0; d < r.shapes.dofs.size(); ++d) {
        const auto direction = parse_direction(r.shapes.dofs[d]);
        if (direction) mode.shape[static_cast<int>(*direction)] = shape.real_shape[d];
      }
      if (!(mode.shape.norm() > 0.0) || !(mode.mode.stiffness_n_per_m > 0.0)) {
        why = fmt::format("mode {}: no usable shape", k);
        break;
      }
      mode.shape.normalize();
      set.modes.push_back(mode);
    }
    if (why.empty() && set.modes.empty()) why = "no modes";
    for (const auto& mode : set.modes) fit.f_hz.push_back(mode.mode.natural_frequency_hz);
    if (why.empty()) {
      campaign.oriented_modes.push_back(std::move(set));
    } else {
      fit.summary.success = false;
      fit.summary.message = why;
      summary.shape_failures.push_back(fit);
    }
    summary.shape_fits.push_back(std::move(fit));
  }
  campaign.modes_processing = describe(options);
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return summary;
}

}  // namespace redmill::fitting
