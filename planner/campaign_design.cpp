#include "planner/campaign_design.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "modal/constants.hpp"
#include "modal/number_format.hpp"
#include "modal/text_file.hpp"
#include "planner/internal/designed_node.hpp"

namespace redmill::planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::istringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) {
    const auto first = cell.find_first_not_of(" \t\r");
    const auto last = cell.find_last_not_of(" \t\r");
    cells.push_back(first == std::string::npos ? "" : cell.substr(first, last - first + 1));
  }
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

}  // namespace

Expected<void> CampaignDesignOptions::check() const {
  if (budget < 1) return fail("budget = " + std::to_string(budget) + ": must be >= 1");
  for (std::size_t i = 0; i < measured.size(); ++i) {
    if (!measured[i].allFinite()) {
      return fail("measured posture " + std::to_string(i + 1) + ": joint angles must be finite");
    }
  }
  if (auto ok = metric.validate(); !ok) return ok;
  GammaSearchOptions kinematic = gamma;
  kinematic.dynamics = false;
  return kinematic.check();
}

Expected<CampaignDesign> design_campaign(const robot::Robot& robot,
                                         const std::vector<ClPoint>& path,
                                         const CampaignDesignOptions& options) {
  if (auto ok = options.check(); !ok) return tl::unexpected(ok.error());
  GammaSearchOptions kinematic = options.gamma;
  kinematic.dynamics = false;
  PlannerInputs inputs;
  inputs.robot = &robot;
  inputs.path = path;
  auto sweep = plan_gamma(inputs, kinematic);
  if (!sweep) return tl::unexpected(sweep.error());

  std::vector<DesignedPosture> nodes;
  for (std::size_t p = 0; p < sweep->candidates.size(); ++p) {
    for (const auto& c : sweep->candidates[p]) {
      if (!c.feasible() || !c.has_q) continue;
      nodes.push_back(designed_node(robot, path, p, c));
    }
  }
  CampaignDesign design;
  design.candidate_nodes = static_cast<int>(nodes.size());
  if (nodes.empty()) {
    return fail("the path has no reachable (point, gamma) node: " + sweep->message);
  }
  if (options.budget > design.candidate_nodes) {
    return fail("budget = " + std::to_string(options.budget) + " exceeds the " +
                std::to_string(design.candidate_nodes) +
                " reachable (point, gamma) nodes of the path");
  }

  // nearest[n]: distance from node n to the nearest posture measured or chosen so far.
  std::vector<double> nearest(nodes.size(), kInf);
  const auto add = [&](const robot::JointVector& q) {
    for (std::size_t n = 0; n < nodes.size(); ++n) {
      nearest[n] = std::min(nearest[n], idw::joint_distance(nodes[n].q, q, options.metric));
    }
  };
  for (const auto& q : options.measured) add(q);
  if (!options.measured.empty()) {
    design.covering_radius_before_rad = *std::max_element(nearest.begin(), nearest.end());
  }
  std::vector<bool> taken(nodes.size(), false);
  for (int k = 0; k < options.budget; ++k) {
    std::size_t pick = 0;
    if (k == 0 && options.measured.empty()) {
      robot::JointVector centroid = robot::JointVector::Zero();
      for (const auto& n : nodes) centroid += n.q;
      centroid /= static_cast<double>(nodes.size());
      double best = kInf;
      for (std::size_t n = 0; n < nodes.size(); ++n) {
        const double d = idw::joint_distance(nodes[n].q, centroid, options.metric);
        if (d < best) {
          best = d;
          pick = n;
        }
      }
    } else {
      double best = -1.0;
      for (std::size_t n = 0; n < nodes.size(); ++n) {
        if (!taken[n] && nearest[n] > best) {
          best = nearest[n];
          pick = n;
        }
      }
    }
    taken[pick] = true;
    DesignedPosture chosen = nodes[pick];
    chosen.nearest_rad = nearest[pick];
    design.postures.push_back(chosen);
    add(chosen.q);
  }
  design.covering_radius_after_rad = *std::max_element(nearest.begin(), nearest.end());
  return design;
}

std::string postures_csv(const CampaignDesign& design) {
  std::ostringstream out;
  const bool variance = design.method == DesignMethod::kVariance;
  out << "posture,point_id,gamma_deg,q1_deg,q2_deg,q3_deg,q4_deg,q5_deg,q6_deg,tcp_x_mm,tcp_y_mm,"
         "tcp_z_mm,nearest_deg";
  out << (variance ? ",rho_sd_sum,objective_sd_sum,decision_sd,decision_sd_reduction\n" : "\n");
  int index = 0;
  DecisionSd previous = design.decision_before;
  for (const auto& p : design.postures) {
    out << "D" << ++index << ',' << p.point_id << ',' << format_number(rad_to_deg(p.gamma_rad));
    for (int j = 0; j < 6; ++j) out << ',' << format_number(rad_to_deg(p.q[j]));
    for (int a = 0; a < 3; ++a) out << ',' << format_number(p.tcp_m[a] * 1e3);
    out << ',' << format_number(rad_to_deg(p.nearest_rad));
    if (variance) {
      const DecisionSd& after = p.decision_after;
      out << ',' << format_number(after.rho_sd_sum) << ','
          << format_number(after.objective_relative_sd_sum) << ',' << format_number(after.total())
          << ',' << format_number(previous.total() - after.total());
      previous = after;
    }
    out << '\n';
  }
  return out.str();
}

Expected<std::vector<DesignedPosture>> read_postures_csv(const std::filesystem::path& file) {
  auto text = read_text_file(file);
  if (!text) return tl::unexpected(text.error());
  std::istringstream in(*text);
  std::string line;
  int line_number = 0;
  std::vector<std::string> header;
  std::vector<int> column;  // point_id, gamma_deg, q1_deg..q6_deg
  const std::vector<std::string> required = {"point_id", "gamma_deg", "q1_deg", "q2_deg",
                                             "q3_deg",   "q4_deg",    "q5_deg", "q6_deg"};
  std::vector<DesignedPosture> postures;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos || line[0] == '#') continue;
    const auto cells = split(line);
    const std::string where = file.string() + ": line " + std::to_string(line_number);
    if (header.empty()) {
      header = cells;
      for (const auto& name : required) {
        const auto at = std::find(header.begin(), header.end(), name);
        if (at == header.end()) return fail(where + ": the header has no column " + name);
        column.push_back(static_cast<int>(at - header.begin()));
      }
      continue;
    }
    if (cells.size() != header.size()) {
      return fail(where + ": " + std::to_string(cells.size()) + " cells, the header has " +
                  std::to_string(header.size()));
    }
    std::vector<double> values;
    for (std::size_t c = 0; c < required.size(); ++c) {
      const std::string& cell = cells[static_cast<std::size_t>(column[c])];
      std::size_t used = 0;
      double value = std::nan("");
      try {
        value = std::stod(cell, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (cell.empty() || used != cell.size() || !std::isfinite(value)) {
        return fail(where + ", column " + required[c] + ": '" + cell + "' is not a finite number");
      }
      values.push_back(value);
    }
    DesignedPosture posture;
    if (values[0] != std::floor(values[0])) {
      return fail(where + ", column point_id: '" + cells[static_cast<std::size_t>(column[0])] +
                  "' is not an integer");
    }
    posture.point_id = static_cast<int>(values[0]);
    posture.line = line_number;
    posture.gamma_rad = deg_to_rad(values[1]);
    for (int j = 0; j < 6; ++j) posture.q[j] = deg_to_rad(values[2 + static_cast<std::size_t>(j)]);
    posture.nearest_rad = std::nan("");
    postures.push_back(posture);
  }
  if (header.empty()) return fail(file.string() + ": empty (no header line)");
  if (postures.empty()) return fail(file.string() + ": no postures after the header");
  return postures;
}

}  // namespace redmill::planner
