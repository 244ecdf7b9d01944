#include "idw/mode_tracking.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <numeric>

namespace redmill::idw {
namespace {

std::string g(double v, const char* format = "%g") {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}

struct Match {
  // Sample mode pi[r] is reference mode r; -1: the sample has no mode for reference r (a hole).
  std::vector<int> permutation;
  double score = -std::numeric_limits<double>::infinity();
  double second = -std::numeric_limits<double>::infinity();
  double worst_mac = 1.0;
};

double pair_score(const ShapedMode& reference, const ShapedMode& candidate) {
  return real_mac(reference.shape, candidate.shape) -
         std::abs(
             std::log(candidate.mode.natural_frequency_hz / reference.mode.natural_frequency_hz));
}

void keep(Match& match, double score, const std::vector<int>& pi) {
  if (score > match.score) {
    match.second = match.score;
    match.score = score;
    match.permutation = pi;
  } else if (score > match.second) {
    match.second = score;
  }
}

// Equal counts: exhaustive over permutations for up to 7 modes, greedy by score beyond.
Match square_match(const std::vector<ShapedMode>& reference, const std::vector<ShapedMode>& set) {
  const int n = static_cast<int>(reference.size());
  Match match;
  std::vector<int> pi(static_cast<std::size_t>(n));
  std::iota(pi.begin(), pi.end(), 0);
  if (n <= 7) {
    do {
      double score = 0.0;
      for (int r = 0; r < n; ++r) score += pair_score(reference[r], set[pi[r]]);
      keep(match, score, pi);
    } while (std::next_permutation(pi.begin(), pi.end()));
  } else {
    std::vector<bool> used(static_cast<std::size_t>(n), false);
    match.score = 0.0;
    match.permutation.assign(static_cast<std::size_t>(n), 0);
    for (int r = 0; r < n; ++r) {
      int best = -1;
      double best_score = -std::numeric_limits<double>::infinity(), next = best_score;
      for (int c = 0; c < n; ++c) {
        if (used[c]) continue;
        const double s = pair_score(reference[r], set[c]);
        if (s > best_score) {
          next = best_score;
          best_score = s;
          best = c;
        } else if (s > next) {
          next = s;
        }
      }
      used[best] = true;
      match.permutation[r] = best;
      match.score += best_score;
      match.second = std::max(match.second, match.score - best_score + next);
    }
  }
  return match;
}

// Fewer modes than slots: each mode to a distinct slot, the largest total score; the slots left
// are holes. Exhaustive over the injective assignments for up to 9 slots, greedy (best pair
// first) beyond.
Match partial_match(const std::vector<ShapedMode>& reference, const std::vector<ShapedMode>& set) {
  const int slots = static_cast<int>(reference.size());
  const int modes = static_cast<int>(set.size());
  Match match;
  std::vector<int> pi(static_cast<std::size_t>(slots), -1);
  std::vector<int> slot_of(static_cast<std::size_t>(modes), -1);
  std::vector<bool> used(static_cast<std::size_t>(slots), false);
  const auto record = [&](double score) {
    std::fill(pi.begin(), pi.end(), -1);
    for (int c = 0; c < modes; ++c) pi[slot_of[c]] = c;
    keep(match, score, pi);
  };
  if (slots <= 9) {
    const std::function<void(int, double)> visit = [&](int c, double score) {
      if (c == modes) {
        record(score);
        return;
      }
      for (int r = 0; r < slots; ++r) {
        if (used[r]) continue;
        used[r] = true;
        slot_of[c] = r;
        visit(c + 1, score + pair_score(reference[r], set[c]));
        used[r] = false;
      }
    };
    visit(0, 0.0);
    return match;
  }
  std::vector<bool> placed(static_cast<std::size_t>(modes), false);
  double total = 0.0;
  for (int k = 0; k < modes; ++k) {
    int best_c = -1, best_r = -1;
    double best = -std::numeric_limits<double>::infinity();
    for (int c = 0; c < modes; ++c) {
      for (int r = 0; !placed[c] && r < slots; ++r) {
        if (!used[r] && pair_score(reference[r], set[c]) > best) {
          best = pair_score(reference[r], set[c]);
          best_c = c;
          best_r = r;
        }
      }
    }
    placed[best_c] = true;
    used[best_r] = true;
    slot_of[best_c] = best_r;
    total += best;
  }
  record(total);
  return match;
}

Match best_match(const std::vector<ShapedMode>& reference, const std::vector<ShapedMode>& set) {
  Match match =
      reference.size() == set.size() ? square_match(reference, set) : partial_match(reference, set);
  for (std::size_t r = 0; r < reference.size(); ++r) {
    const int c = match.permutation[r];
    if (c >= 0) {
      match.worst_mac = std::min(match.worst_mac, real_mac(reference[r].shape, set[c].shape));
    }
  }
  return match;
}

}  // namespace

double real_mac(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double aa = a.squaredNorm(), bb = b.squaredNorm();
  if (!(aa > 0.0) || !(bb > 0.0)) return 0.0;
  const double ab = a.dot(b);
  return ab * ab / (aa * bb);
}

bool TrackedModes::complete() const {
  for (const auto& mask : present) {
    if (std::find(mask.begin(), mask.end(), false) != mask.end()) return false;
  }
  return true;
}

Expected<TrackedModes> track_modes(const std::vector<JointVector>& q,
                                   const std::vector<std::vector<ShapedMode>>& sets,
                                   const std::vector<std::string>& names,
                                   const TrackingOptions& options) {
  const std::size_t n = sets.size();
  if (q.size() != n || names.size() != n) return fail("mode tracking: inconsistent inputs");
  TrackedModes result;
  if (n == 0) return result;
  std::size_t first = 0;
  for (std::size_t s = 0; s < n; ++s) {
    if (sets[s].size() > sets[first].size()) first = s;
    for (std::size_t r = 0; r < sets[s].size(); ++r) {
      const auto& m = sets[s][r];
      if (!m.shape.allFinite() || !(m.shape.norm() > 0.0) || !(m.mode.natural_frequency_hz > 0.0)) {
        return fail("mode tracking: " + names[s] + ", mode " + std::to_string(r) + ": shape (" +
                    g(m.shape.x()) + ", " + g(m.shape.y()) + ", " + g(m.shape.z()) + ") at " +
                    g(m.mode.natural_frequency_hz) +
                    " Hz: the shape must be finite and not of zero length, the frequency > 0");
      }
    }
  }
  result.sets.resize(n);
  result.present.resize(n);
  result.matched_to.assign(n, -1);
  result.sets[first] = sets[first];
  for (auto& m : result.sets[first]) m.shape.normalize();
  result.present[first].assign(sets[first].size(), true);
  // The first sample has the most modes, so every later one fits into its slots.
  const std::size_t slots = sets[first].size();
  // Prim's minimum spanning tree from the first fullest sample.
  std::vector<bool> done(n, false);
  std::vector<std::size_t> visited_order = {first};
  std::vector<double> distance(n, std::numeric_limits<double>::infinity());
  std::vector<int> parent(n, -1);
  done[first] = true;
  for (std::size_t s = 0; s < n; ++s) {
    if (s == first) continue;
    distance[s] = joint_distance(q[s], q[first], options.metric);
    parent[s] = static_cast<int>(first);
  }
  for (std::size_t visited = 1; visited < n; ++visited) {
    std::size_t next = n;
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t s = 0; s < n; ++s) {
      if (!done[s] && distance[s] < nearest) {
        nearest = distance[s];
        next = s;
      }
    }
    if (next == n) {  // only non-finite distances are left
      for (std::size_t s = 0; s < n; ++s) {
        if (!done[s]) next = s;
      }
    }
    const auto p = static_cast<std::size_t>(parent[next]);
    // Each slot as the nearest tracked sample that has it sees it (the spanning-tree parent, the
    // nearest tracked sample, unless it has a hole there).
    std::vector<ShapedMode> reference(slots);
    {
      std::vector<double> to_done(n, std::numeric_limits<double>::infinity());
      for (std::size_t d : visited_order)
        to_done[d] = joint_distance(q[next], q[d], options.metric);
      for (std::size_t r = 0; r < slots; ++r) {
        std::size_t from = p;
        if (!result.present[p][r]) {
          double best = std::numeric_limits<double>::infinity();
          for (std::size_t d : visited_order) {
            if (result.present[d][r] && (to_done[d] < best || from == p)) {
              best = to_done[d];
              from = d;
            }
          }
        }
        reference[r] = result.sets[from][r];
      }
    }
    const Match match = best_match(reference, sets[next]);
    auto& tracked = result.sets[next];
    auto& mask = result.present[next];
    tracked.assign(slots, ShapedMode{Mode{}, Eigen::Vector3d::Zero()});
    mask.assign(slots, false);
    for (std::size_t r = 0; r < slots; ++r) {
      const int c = match.permutation[r];
      if (c < 0) continue;
      ShapedMode m = sets[next][static_cast<std::size_t>(c)];
      m.shape.normalize();
      if (m.shape.dot(reference[r].shape) < 0.0) m.shape = -m.shape;
      tracked[r] = m;
      mask[r] = true;
    }
    result.matched_to[next] = static_cast<int>(p);
    result.worst_mac = std::min(result.worst_mac, match.worst_mac);
    if (match.worst_mac < options.min_mac || match.score - match.second < options.min_margin) {
      result.ambiguities.push_back(
          names[next] + " vs " + names[p] + ": mode tracking is ambiguous (smallest matched MAC " +
          g(match.worst_mac, "%.3f") + ", the next assignment scores " +
          g(match.score - match.second, "%.3f") + " below the chosen one)");
    }
    done[next] = true;
    visited_order.push_back(next);
    for (std::size_t s = 0; s < n; ++s) {
      if (done[s]) continue;
      const double d = joint_distance(q[s], q[next], options.metric);
      if (d < distance[s]) {
        distance[s] = d;
        parent[s] = static_cast<int>(next);
      }
    }
  }
  result.carriers.assign(slots, 0);
  for (std::size_t s = 0; s < n; ++s) {
    for (std::size_t r = 0; r < slots; ++r) result.carriers[r] += result.present[s][r] ? 1 : 0;
  }
  return result;
}

}  // namespace redmill::idw
