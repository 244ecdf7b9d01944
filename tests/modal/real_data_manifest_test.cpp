// Real records through a manifest: the five pyFRF hits (datasets/pyfrf_impact_5hits) and every
// time history of the pyuff UFF 58 / 58b corpus (datasets/pyuff_uff58_corpus). The stored samples
// are compared with values decoded here independently of redmill's readers (NPY bytes at their
// documented offset; UFF ASCII numbers and 58b binary blocks located from the headers).
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <sstream>

#include "modal/campaign_io.hpp"
#include "modal/campaign_manifest.hpp"
#include "tests/support/test_support.hpp"

namespace redmill {
namespace {

namespace fs = std::filesystem;
using redmill::testing::slurp;

Expected<ResolvedPose> joint_angles_as_given(const ManifestPose& pose) {
  ResolvedPose r;
  for (int j = 0; j < 6; ++j) r.q_rad[j] = pose.q_deg[j] * 3.14159265358979323846 / 180.0;
  return r;
}

// Values of the k-th dataset 58 of a UFF file: ASCII numbers up to the closing "-1", or the
// binary block of a 58b dataset (byte count in its header line, element width from record 7).
std::vector<double> uff_values(const std::string& text, int k) {
  std::istringstream in(text);
  std::string line;
  int seen = -1;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string code;
    fields >> code;
    if (code != "58" && code != "58b") continue;
    if (++seen < k) continue;
    long bytes = 0;
    if (code == "58b") {
      long ignored = 0;
      fields >> ignored >> ignored >> ignored >> bytes;
    }
    std::string header[11];
    for (auto& h : header) std::getline(in, h);
    const int data_type = std::stoi(header[6].substr(0, 10));
    std::vector<double> values;
    if (code == "58b") {
      const auto start = static_cast<std::size_t>(in.tellg());
      const int width = data_type == 2 ? 4 : 8;
      for (long b = 0; b < bytes; b += width) {
        if (width == 4) {
          float v;
          std::memcpy(&v, text.data() + start + static_cast<std::size_t>(b), 4);
          values.push_back(v);
        } else {
          double v;
          std::memcpy(&v, text.data() + start + static_cast<std::size_t>(b), 8);
          values.push_back(v);
        }
      }
      return values;
    }
    while (std::getline(in, line)) {
      std::istringstream numbers(line);
      std::string item;
      bool end = false;
      while (numbers >> item) {
        if (item == "-1") {
          end = true;
          break;
        }
        values.push_back(std::stod(item));
      }
      if (end) break;
    }
    return values;
  }
  return {};
}

// A 1-D float64 NPY of n samples (a stand-in force channel for single-channel files).
void write_force_npy(const fs::path& path, std::size_t n) {
  std::string header =
      "{'descr': '<f8', 'fortran_order': False, 'shape': (" + std::to_string(n) + ",), }";
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::string bytes = "\x93NUMPY\x01";
  bytes.push_back('\0');
  bytes.push_back(static_cast<char>(header.size()));
  bytes.push_back('\0');
  bytes += header;
  for (std::size_t k = 0; k < n; ++k) {
    const double v = k < 3 ? 1.0 : 0.0;
    char raw[8];
    std::memcpy(raw, &v, 8);
    bytes.append(raw, 8);
  }
  std::ofstream(path, std::ios::binary) << bytes;
}

TEST(RealDataManifest, FivePyfrfHitsImportAsTheBundledCampaign) {
  testing::TemporaryFolder folder;
  const fs::path data = testing::datasets_dir() / "pyfrf_impact_5hits";
  std::string manifest =
      "posture,q1_deg,q2_deg,q3_deg,q4_deg,q5_deg,q6_deg,hit_direction,file,time_channel,"
      "force_channel,response_channels\n";
  for (int k = 1; k <= 5; ++k) {
    manifest += "hammer point,0,0,0,0,0,0,x," +
                (data / ("measurements_" + std::to_string(k) + ".npy")).string() + ",0,1,x=2\n";
  }
  std::ofstream(folder / "m.csv") << manifest;
  Campaign c;
  auto imported = import_manifest(folder / "m.csv", joint_angles_as_given, c);
  ASSERT_TRUE(imported) << imported.error().message;
  ASSERT_EQ(c.records.size(), 5u);
  auto bundled = read_campaign(data / "campaign.h5");
  ASSERT_TRUE(bundled) << bundled.error().message;
  for (int k = 0; k < 5; ++k) {
    const ImpactRecord& r = c.records[static_cast<std::size_t>(k)];
    EXPECT_EQ(r.sample_rate_hz, 25600.0);
    EXPECT_EQ(r.hit_index, k);
    EXPECT_EQ(r.force_unit, ChannelUnit::kPhysical);
    // NPY 1.0, header 70 bytes: row r, sample n at byte 80 + 8 (25600 r + n) (the README).
    const std::string bytes = slurp(data / ("measurements_" + std::to_string(k + 1) + ".npy"));
    ASSERT_EQ(bytes.size(), 614480u);
    ASSERT_EQ(r.force.size(), 25600);
    for (int n = 0; n < 25600; ++n) {
      double force, accel;
      std::memcpy(&force, bytes.data() + 80 + 8 * (25600 + n), 8);
      std::memcpy(&accel, bytes.data() + 80 + 8 * (2 * 25600 + n), 8);
      ASSERT_EQ(r.force[n], force) << "hit " << k << " sample " << n;
      ASSERT_EQ(r.response[n], accel) << "hit " << k << " sample " << n;
    }
    EXPECT_EQ(r.force, bundled->records[static_cast<std::size_t>(k)].force);
    EXPECT_EQ(r.response, bundled->records[static_cast<std::size_t>(k)].response);
  }
}

struct CorpusFile {
  const char* name;
  std::size_t samples;
  double rate_hz;
};

TEST(RealDataManifest, EveryUffCorpusTimeHistoryIsStoredAsTheFileHoldsIt) {
  testing::TemporaryFolder folder;
  const fs::path corpus = testing::datasets_dir() / "pyuff_uff58_corpus";
  // Single-channel files: the time history is the response, paired with a stand-in force file
  // (force_file) of the same length; the corpus holds no impact tests.
  const CorpusFile singles[] = {{"Sample_UFF58_ascii.uff", 79292, 65536.0},
                                {"Sample_UFF58b_bin.uff", 79292, 65536.0},
                                {"binary8byte.uff", 250, 100.0},
                                {"time-history-not-all-columns-filled.uff", 13, 20000.0}};
  std::string manifest =
      "posture,q1_deg,q2_deg,q3_deg,q4_deg,q5_deg,q6_deg,hit_direction,file,force_file,"
      "force_channel,response_channels\n";
  int q = 0;
  for (const auto& f : singles) {
    write_force_npy(folder / (std::string(f.name) + ".force.npy"), f.samples);
    manifest += "p" + std::to_string(q) + "," + std::to_string(q) + ",0,0,0,0,0,z," +
                (corpus / f.name).string() + "," + f.name + ".force.npy,0,z=0\n";
    ++q;
  }
  // Four time histories of one acquisition: channel 0 carried as the force, 1..3 as x, y, z.
  const std::string mpstd = "MPSTD_Set001_2024_10_08_10_27_07.uff";
  manifest += "p9,9,0,0,0,0,0,z," + (corpus / mpstd).string() + ",,0,x=1;y=2;z=3\n";
  std::ofstream(folder / "m.csv") << manifest;
  Campaign c;
  auto imported = import_manifest(folder / "m.csv", joint_angles_as_given, c);
  ASSERT_TRUE(imported) << imported.error().message;
  ASSERT_EQ(c.records.size(), 7u);
  for (std::size_t k = 0; k < 4; ++k) {
    const ImpactRecord& r = c.records[k];
    const auto expected = uff_values(slurp(corpus / singles[k].name), 0);
    ASSERT_EQ(expected.size(), singles[k].samples) << singles[k].name;
    ASSERT_EQ(static_cast<std::size_t>(r.response.size()), expected.size()) << singles[k].name;
    for (std::size_t n = 0; n < expected.size(); ++n) {
      ASSERT_EQ(r.response[static_cast<Eigen::Index>(n)], expected[n])
          << singles[k].name << " sample " << n;
    }
    EXPECT_EQ(r.sample_rate_hz, singles[k].rate_hz) << singles[k].name;
  }
  const std::string text = slurp(corpus / mpstd);
  const auto force = uff_values(text, 0);
  ASSERT_EQ(force.size(), 222400u);
  for (int axis = 0; axis < 3; ++axis) {
    const ImpactRecord& r = c.records[4 + static_cast<std::size_t>(axis)];
    EXPECT_EQ(r.sample_rate_hz, 3200.0);
    EXPECT_EQ(static_cast<int>(r.response_direction), axis);
    const auto expected = uff_values(text, axis + 1);
    ASSERT_EQ(expected.size(), 222400u);
    for (std::size_t n = 0; n < expected.size(); ++n) {
      ASSERT_EQ(r.response[static_cast<Eigen::Index>(n)], expected[n]) << "channel " << axis + 1;
      ASSERT_EQ(r.force[static_cast<Eigen::Index>(n)], force[n]);
    }
  }
}

}  // namespace
}  // namespace redmill
