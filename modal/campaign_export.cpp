// `export_campaign` of modal/campaign_manifest.hpp: records -> NPY files + a manifest that
// imports them again.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <tuple>

#include "modal/campaign_manifest.hpp"
#include "modal/constants.hpp"
#include "modal/internal/npy_array.hpp"

namespace redmill {
namespace {

constexpr double kMillivoltPerVolt = 1e3;

std::string number(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

// Rows: time_s, force, then each response; float64, C order, shape (rows, n).
std::string npy_bytes(const std::vector<const ImpactRecord*>& channels) {
  const ImpactRecord& first = *channels.front();
  const Eigen::Index n = first.force.size();
  const std::size_t rows = channels.size() + 2;
  std::string bytes = npy::float64_header(rows, static_cast<std::size_t>(n));
  for (Eigen::Index k = 0; k < n; ++k) {
    npy::append_float64(bytes, static_cast<double>(k) / first.sample_rate_hz);
  }
  for (double v : first.force) npy::append_float64(bytes, v);
  for (const ImpactRecord* r : channels) {
    for (double v : r->response) npy::append_float64(bytes, v);
  }
  return bytes;
}

// Records that can share one file and one manifest row: same hit, same force, same settings.
bool same_hit(const ImpactRecord& a, const ImpactRecord& b) {
  return a.posture_index == b.posture_index && a.excitation_direction == b.excitation_direction &&
         a.hit_index == b.hit_index && a.sample_rate_hz == b.sample_rate_hz &&
         a.pretrigger_samples == b.pretrigger_samples &&
         a.force_sensitivity_v_per_n == b.force_sensitivity_v_per_n &&
         a.response_sensitivity_v_per_si == b.response_sensitivity_v_per_si &&
         a.force_range == b.force_range && a.response_range == b.response_range &&
         a.force_step == b.force_step && a.response_step == b.response_step &&
         a.force.size() == b.force.size() && a.force == b.force &&
         a.response_direction != b.response_direction;
}

}  // namespace

Expected<CampaignExportSummary> export_campaign(const Campaign& campaign,
                                                const std::filesystem::path& directory,
                                                bool overwrite, const AtomicWriteOptions& options) {
  CampaignExportSummary summary;
  summary.manifest = directory / "manifest.csv";
  std::error_code ec;
  if (!overwrite && std::filesystem::exists(summary.manifest, ec)) {
    return fail(summary.manifest.string() + ": exists (pass --force to replace it)");
  }
  for (std::size_t k = 0; k < campaign.records.size(); ++k) {
    const ImpactRecord& r = campaign.records[k];
    if (r.response_quantity != ResponseQuantity::kAcceleration) {
      return fail("record " + std::to_string(k) + ": response is " +
                  std::string(to_string(r.response_quantity)) +
                  "; a manifest holds accelerations (response_sensitivity_mv_per_ms2)");
    }
  }
  std::filesystem::create_directories(directory / "hits", ec);
  if (ec) return fail((directory / "hits").string() + ": cannot create: " + ec.message());

  const std::string robot_name = campaign.robot.format == "urdf" ? "robot.urdf" : "robot.toml";
  if (!campaign.robot.text.empty()) {
    if (auto w = write_text_atomically(directory / robot_name, campaign.robot.text, options); !w) {
      return tl::unexpected(w.error());
    }
  }

  std::string manifest =
      "posture,point_id,q1_deg,q2_deg,q3_deg,q4_deg,q5_deg,q6_deg,gamma_deg,hit_direction,file,"
      "time_channel,force_channel,response_channels,force_sensitivity_mv_per_n,"
      "response_sensitivity_mv_per_ms2,sampling_hz,pretrigger_samples,force_range,"
      "response_range,force_step,response_step\n";
  std::size_t k = 0;
  while (k < campaign.records.size()) {
    std::vector<const ImpactRecord*> hit{&campaign.records[k]};
    std::size_t next = k + 1;
    while (next < campaign.records.size() && same_hit(*hit.front(), campaign.records[next])) {
      bool repeated = false;
      for (const auto* r : hit)
        repeated = repeated || r->response_direction == campaign.records[next].response_direction;
      if (repeated) break;
      hit.push_back(&campaign.records[next++]);
    }
    const ImpactRecord& r = *hit.front();
    char name[64];
    std::snprintf(name, sizeof name, "hits/hit_%05zu.npy", summary.files);
    if (auto w = write_text_atomically(directory / name, npy_bytes(hit), options); !w) {
      return tl::unexpected(w.error());
    }
    std::string responses;
    for (std::size_t c = 0; c < hit.size(); ++c) {
      responses += (c ? ";" : "") + std::string(to_string(hit[c]->response_direction)) + "=" +
                   std::to_string(c + 2);
    }
    const Posture& p = campaign.postures.at(static_cast<std::size_t>(r.posture_index));
    std::string row = "p" + std::to_string(r.posture_index) + "," + std::to_string(p.point_id);
    for (double q : p.q_rad) row += "," + number(q * kDegPerRad);
    row += "," + number(p.gamma_rad * kDegPerRad);
    row += "," + std::string(to_string(r.excitation_direction)) + "," + name + ",0,1," + responses;
    row += "," + (r.force_unit == ChannelUnit::kVolt
                      ? number(r.force_sensitivity_v_per_n * kMillivoltPerVolt)
                      : std::string());
    row += "," + (r.response_unit == ChannelUnit::kVolt
                      ? number(r.response_sensitivity_v_per_si * kMillivoltPerVolt)
                      : std::string());
    row += "," + number(r.sample_rate_hz) + "," + std::to_string(r.pretrigger_samples);
    for (double v : {r.force_range, r.response_range, r.force_step, r.response_step}) {
      row += "," + number(v);
    }
    manifest += row + "\n";
    summary.records += hit.size();
    ++summary.files;
    k = next;
  }
  if (auto w = write_text_atomically(summary.manifest, manifest, options); !w) {
    return tl::unexpected(w.error());
  }
  return summary;
}

}  // namespace redmill
