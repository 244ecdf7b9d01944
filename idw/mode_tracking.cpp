#include "idw/mode_tracking.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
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
  std::vector<int> permutation;  // sample mode pi[r] is reference mode r
  double score = -std::numeric_limits<double>::infinity();
  double second = -std::numeric_limits<double>::infinity();
  double worst_mac = 1.0;
};

double pair_score(const ShapedMode& reference, const ShapedMode& candidate) {
  return real_mac(reference.shape, candidate.shape) -
         std::abs(
             std::log(candidate.mode.natural_frequency_hz / reference.mode.natural_frequency_hz));
}

// Exhaustive over permutations for up to 7 modes, greedy by score beyond.
Match best_match(const std::vector<ShapedMode>& reference, const std::vector<ShapedMode>& set) {
  const int n = static_cast<int>(reference.size());
  Match match;
  std::vector<int> pi(static_cast<std::size_t>(n));
  std::iota(pi.begin(), pi.end(), 0);
  if (n <= 7) {
    do {
      double score = 0.0;
      for (int r = 0; r < n; ++r) score += pair_score(reference[r], set[pi[r]]);
      if (score > match.score) {
        match.second = match.score;
        match.score = score;
        match.permutation = pi;
      } else if (score > match.second) {
        match.second = score;
      }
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
  for (int r = 0; r < n; ++r) {
    match.worst_mac =
        std::min(match.worst_mac, real_mac(reference[r].shape, set[match.permutation[r]].shape));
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

Expected<TrackedModes> track_modes(const std::vector<JointVector>& q,
                                   const std::vector<std::vector<ShapedMode>>& sets,
                                   const std::vector<std::string>& names,
                                   const TrackingOptions& options) {
  const std::size_t n = sets.size();
  if (q.size() != n || names.size() != n) return fail("mode tracking: inconsistent inputs");
  TrackedModes result;
  if (n == 0) return result;
  for (std::size_t s = 0; s < n; ++s) {
    if (sets[s].size() != sets[0].size()) {
      return fail("mode tracking: " + names[s] + ": " + std::to_string(sets[s].size()) +
                  " oriented modes, " + names[0] + " has " + std::to_string(sets[0].size()) +
                  " (every posture needs the same count)");
    }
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
  result.matched_to.assign(n, -1);
  result.sets[0] = sets[0];
  for (auto& m : result.sets[0]) m.shape.normalize();
  // Prim's minimum spanning tree from sample 0.
  std::vector<bool> done(n, false);
  std::vector<double> distance(n, std::numeric_limits<double>::infinity());
  std::vector<int> parent(n, -1);
  done[0] = true;
  for (std::size_t s = 1; s < n; ++s) {
    distance[s] = joint_distance(q[s], q[0], options.metric);
    parent[s] = 0;
  }
  for (std::size_t visited = 1; visited < n; ++visited) {
    std::size_t next = 0;
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t s = 0; s < n; ++s) {
      if (!done[s] && distance[s] < nearest) {
        nearest = distance[s];
        next = s;
      }
    }
    if (next == 0) {  // only non-finite distances are left
      for (std::size_t s = 0; s < n; ++s) {
        if (!done[s]) next = s;
      }
    }
    const auto p = static_cast<std::size_t>(parent[next]);
    const Match match = best_match(result.sets[p], sets[next]);
    auto& tracked = result.sets[next];
    for (std::size_t r = 0; r < sets[next].size(); ++r) {
      ShapedMode m = sets[next][static_cast<std::size_t>(match.permutation[r])];
      m.shape.normalize();
      if (m.shape.dot(result.sets[p][r].shape) < 0.0) m.shape = -m.shape;
      tracked.push_back(m);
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
    for (std::size_t s = 0; s < n; ++s) {
      if (done[s]) continue;
      const double d = joint_distance(q[s], q[next], options.metric);
      if (d < distance[s]) {
        distance[s] = d;
        parent[s] = static_cast<int>(next);
      }
    }
  }
  return result;
}

}  // namespace redmill::idw
