#include "fitting/stabilization.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "fitting/internal/lsfd_gram.hpp"
#include "fitting/lsfd.hpp"

namespace redmill::fitting {
namespace {

struct Cluster {
  std::vector<const DiagramPole*> members;
  double median_hz() const {
    std::vector<double> f;
    for (const auto* m : members) f.push_back(m->pole.natural_frequency_hz());
    std::sort(f.begin(), f.end());
    return f[f.size() / 2];
  }
  const DiagramPole* representative() const {
    const double median = median_hz();
    const DiagramPole* best = members.front();
    for (const auto* m : members) {
      if (std::abs(m->pole.natural_frequency_hz() - median) <
          std::abs(best->pole.natural_frequency_hz() - median)) {
        best = m;
      }
    }
    return best;
  }
};

std::vector<Cluster> cluster(std::vector<const DiagramPole*> poles, double width) {
  std::sort(poles.begin(), poles.end(), [](const DiagramPole* a, const DiagramPole* b) {
    return a->pole.natural_frequency_hz() < b->pole.natural_frequency_hz();
  });
  std::vector<Cluster> out;
  for (const auto* p : poles) {
    const double f = p->pole.natural_frequency_hz();
    if (out.empty() || f - out.back().members.back()->pole.natural_frequency_hz() > width * f) {
      out.emplace_back();
    }
    out.back().members.push_back(p);
  }
  return out;
}

// The LSFD residues of one order's poles: from the partial-fraction Gram matrix where it
// applies, else (and as the reference) estimate_residues.
std::optional<std::vector<ResidueModel>> order_residues(const FrfBand& band,
                                                        const std::vector<Pole>& poles, bool gram) {
  if (gram) {
    if (auto models = internal::estimate_residues_gram(band, poles)) return models;
  }
  if (auto models = estimate_residues(band, poles)) return std::move(*models);
  return std::nullopt;
}

}  // namespace

std::size_t StabilizationDiagram::stable_count() const {
  std::size_t n = 0;
  for (const auto& order : poles)
    for (const auto& p : order) n += p.stable() ? 1 : 0;
  return n;
}

StabilizationDiagram build_stabilization_diagram(const FrfBand& band, const PoleSweep& sweep,
                                                 const StabilizationOptions& options) {
  StabilizationDiagram diagram;
  diagram.method = sweep.method;
  diagram.orders = sweep.orders;
  const bool use_residue = options.residue_tolerance > 0.0;
  const bool from_model = options.residue_source == ResidueSource::kModel &&
                          sweep.residues.size() == sweep.poles.size();
  for (std::size_t i = 0; i < sweep.poles.size(); ++i) {
    std::vector<DiagramPole> row;
    std::vector<Eigen::VectorXcd> residues(sweep.poles[i].size(),
                                           Eigen::VectorXcd::Zero(band.frfs()));
    if (use_residue && !sweep.poles[i].empty()) {
      if (from_model) {
        residues = sweep.residues[i];
      } else if (auto models = order_residues(band, sweep.poles[i], options.lsfd_gram)) {
        for (std::size_t j = 0; j < residues.size(); ++j) {
          for (std::size_t o = 0; o < models->size(); ++o) {
            residues[j](static_cast<Eigen::Index>(o)) = (*models)[o].residues[j];
          }
        }
      }
    }
    for (std::size_t j = 0; j < sweep.poles[i].size(); ++j) {
      DiagramPole d;
      d.pole = sweep.poles[i][j];
      d.residues = residues[j];
      d.residue = d.residues.size() > 0 ? d.residues(0) : std::complex<double>(0.0, 0.0);
      if (i > 0 && !diagram.poles[i - 1].empty()) {
        const DiagramPole* nearest = nullptr;
        for (const auto& q : diagram.poles[i - 1]) {
          if (!nearest ||
              std::abs(q.pole.natural_frequency_hz() - d.pole.natural_frequency_hz()) <
                  std::abs(nearest->pole.natural_frequency_hz() - d.pole.natural_frequency_hz())) {
            nearest = &q;
          }
        }
        const double f = d.pole.natural_frequency_hz(), fq = nearest->pole.natural_frequency_hz();
        const double z = d.pole.damping_ratio(), zq = nearest->pole.damping_ratio();
        d.frequency_stable = std::abs(f - fq) < options.frequency_tolerance * fq;
        d.damping_stable =
            std::abs(z - zq) < options.damping_tolerance * zq ||
            2.0 * std::abs(z - zq) * f < options.bandwidth_tolerance_bins * band.df_hz;
        d.residue_stable = !use_residue || (d.residues - nearest->residues).norm() <
                                               options.residue_tolerance * nearest->residues.norm();
      }
      row.push_back(d);
    }
    diagram.poles.push_back(std::move(row));
  }
  return diagram;
}

PoleSelection select_poles(const StabilizationDiagram& diagram,
                           const PoleSelectionOptions& options) {
  PoleSelection selection;
  std::vector<const DiagramPole*> stable;
  for (const auto& order : diagram.poles)
    for (const auto& p : order)
      if (p.stable()) stable.push_back(&p);
  if (!options.near_hz.empty()) {
    for (const double target : options.near_hz) {
      std::vector<const DiagramPole*> near;
      for (const auto* p : stable) {
        if (std::abs(p->pole.natural_frequency_hz() - target) <= options.near_tolerance * target) {
          near.push_back(p);
        }
      }
      if (near.empty() && options.near_allow_frequency_stable) {
        for (const auto& order : diagram.poles) {
          for (const auto& p : order) {
            if (p.frequency_stable && p.residue_stable &&
                std::abs(p.pole.natural_frequency_hz() - target) <=
                    options.near_tolerance * target) {
              near.push_back(&p);
            }
          }
        }
        if (near.size() >= 2) {
          selection.warnings.push_back(fmt::format(
              "mode near {:g} Hz taken from poles stable in frequency and residue only (damping "
              "did not settle)",
              target));
        } else {
          near.clear();
        }
      }
      if (near.empty()) {
        selection.problems.push_back(fmt::format("no stable pole within {:g}% of {:g} Hz",
                                                 100.0 * options.near_tolerance, target));
        continue;
      }
      // The best cluster not already taken by an earlier request: two requests are never merged
      // into one mode silently.
      auto clusters = cluster(near, options.cluster_width);
      const Cluster* best = nullptr;
      const Cluster* taken = nullptr;
      for (const auto& c : clusters) {
        bool used = false;
        for (const Pole& p : selection.poles) used = used || p.s == c.representative()->pole.s;
        if (used) {
          taken = &c;
          continue;
        }
        if (!best || c.members.size() > best->members.size() ||
            (c.members.size() == best->members.size() &&
             std::abs(c.median_hz() - target) < std::abs(best->median_hz() - target))) {
          best = &c;
        }
      }
      if (!best) {
        selection.problems.push_back(fmt::format(
            "requested {:g} Hz finds only the mode at {:.6g} Hz, already taken by another "
            "request (requests are not merged; ask for that mode once)",
            target, taken->representative()->pole.natural_frequency_hz()));
        continue;
      }
      selection.poles.push_back(best->representative()->pole);
      selection.cluster_sizes.push_back(static_cast<int>(best->members.size()));
    }
  } else {
    const auto needed = std::max<std::size_t>(
        static_cast<std::size_t>(std::max(options.min_cluster_size, 1)),
        static_cast<std::size_t>(
            std::ceil(options.min_cluster_fraction * static_cast<double>(diagram.orders.size()))));
    for (const auto& c : cluster(stable, options.cluster_width)) {
      if (c.members.size() < needed) continue;
      selection.poles.push_back(c.representative()->pole);
      selection.cluster_sizes.push_back(static_cast<int>(c.members.size()));
    }
    if (selection.poles.empty()) {
      selection.problems.push_back(fmt::format(
          "no cluster of at least {} stable poles in the stabilization diagram ({} stable poles)",
          needed, stable.size()));
    }
  }
  // By frequency, and no pole twice.
  std::vector<std::size_t> idx(selection.poles.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
    return selection.poles[a].natural_frequency_hz() < selection.poles[b].natural_frequency_hz();
  });
  PoleSelection sorted;
  sorted.problems = selection.problems;
  sorted.warnings = selection.warnings;
  if (!options.near_hz.empty() && options.keep_companions) {
    PoleSelectionOptions automatic = options;
    automatic.near_hz.clear();
    for (const Pole& candidate : select_poles(diagram, automatic).poles) {
      bool requested = false;
      for (const double target : options.near_hz) {
        requested = requested || std::abs(candidate.natural_frequency_hz() - target) <=
                                     options.near_tolerance * target;
      }
      if (!requested) sorted.companions.push_back(candidate);
    }
  }
  for (const std::size_t i : idx) {
    if (!sorted.poles.empty() && sorted.poles.back().s == selection.poles[i].s) continue;
    sorted.poles.push_back(selection.poles[i]);
    sorted.cluster_sizes.push_back(selection.cluster_sizes[i]);
  }
  return sorted;
}

}  // namespace redmill::fitting
