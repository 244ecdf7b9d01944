#include "modal/record_io.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>

#include "modal/uff58.hpp"
#include "tests/modal/impact_simulation.hpp"
#include "tests/support/test_support.hpp"

namespace redmill {
namespace {

namespace fs = std::filesystem;
using redmill::testing::slurp;

ImpactRecord small_record() {
  auto r = testing::simulate_hit(testing::two_dof_system(), {{0.002, 0.002, 80.0}}, 4096.0, 512,
                                 ResponseQuantity::kAcceleration);
  r.hit_index = 0;
  r.excitation_direction = Direction::kY;
  r.response_direction = Direction::kY;
  return r;
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

void expect_error(const Expected<std::vector<ImpactRecord>>& result,
                  const std::vector<std::string>& parts) {
  ASSERT_FALSE(result) << "expected an error";
  for (const auto& part : parts) {
    EXPECT_NE(result.error().message.find(part), std::string::npos)
        << "'" << part << "' not in: " << result.error().message;
  }
}

TEST(RecordIo, CsvAndNpyRoundTripExactly) {
  testing::TemporaryFolder folder;
  const auto record = small_record();
  for (const char* name : {"hit.csv", "hit.npy"}) {
    const fs::path path = folder / name;
    const auto written = fs::path(name).extension() == ".csv" ? write_record_csv(path, record)
                                                              : write_record_npy(path, record);
    ASSERT_TRUE(written) << written.error().message;
    auto read = read_records(path, ResponseQuantity::kAcceleration);
    ASSERT_TRUE(read) << read.error().message;
    ASSERT_EQ(read->size(), 1u);
    EXPECT_DOUBLE_EQ((*read)[0].sample_rate_hz, 4096.0);
    EXPECT_EQ((*read)[0].force, record.force) << name;  // %.17g and float64: exact
    EXPECT_EQ((*read)[0].response, record.response) << name;
  }
}

TEST(RecordIo, BadCsvInputNamesFileLineAndColumn) {
  testing::TemporaryFolder folder;
  const fs::path path = folder / "bad.csv";
  const std::string head = "time_s,force_N,response\n0,0,0\n0.001,1,2\n";
  write_text(path, head + "0.002,nan,3\n0.003,1,1\n");
  expect_error(read_records(path, ResponseQuantity::kAcceleration),
               {"bad.csv", "line 4", "column force_N", "not finite"});
  write_text(path, head + "0.002,1,inf\n");
  expect_error(read_records(path, ResponseQuantity::kAcceleration),
               {"line 4", "column response", "not finite"});
  write_text(path, head + "0.002,1\n");
  expect_error(read_records(path, ResponseQuantity::kAcceleration),
               {"bad.csv", "line 4", "2 columns"});
  write_text(path, head + "0.0025,1,1\n0.003,1,1\n");
  expect_error(read_records(path, ResponseQuantity::kAcceleration),
               {"bad.csv", "line 4", "column time_s", "uniform"});
  write_text(path, "time_s,force_N,response\n0,0,1\n0.001,0,2\n0.002,0,3\n");
  expect_error(read_records(path, ResponseQuantity::kAcceleration), {"bad.csv", "force_N is zero"});
  write_text(path, "t,f,x\n0,1,1\n");
  expect_error(read_records(path, ResponseQuantity::kAcceleration),
               {"bad.csv", "line 1", "time_s,force_N,response"});
  write_text(path, head + "0.002,abc,1\n");
  expect_error(read_records(path, ResponseQuantity::kAcceleration),
               {"line 4", "column force_N", "'abc' is not a number"});
}

TEST(RecordIo, BadNpyAndUnknownExtension) {
  testing::TemporaryFolder folder;
  auto record = small_record();
  const fs::path path = folder / "hit.npy";
  ASSERT_TRUE(write_record_npy(path, record));
  std::string bytes = slurp(path);
  // Sample 10 of the force row -> NaN.
  const double nan = std::nan("");
  std::string patched = bytes;
  std::memcpy(patched.data() + (patched.size() - 2 * 512 * 8) + 10 * 8, &nan, 8);
  write_text(path, patched);
  expect_error(read_records(path, ResponseQuantity::kAcceleration),
               {"hit.npy", "row 1 (force_N)", "column 10", "not finite"});
  patched = bytes;
  patched.replace(patched.find("<f8"), 3, "<f4");
  write_text(path, patched);
  expect_error(read_records(path, ResponseQuantity::kAcceleration), {"hit.npy", "descr '<f4'"});
  patched = bytes;
  patched.replace(patched.find("(3, 512)"), 8, "(2, 512)");
  write_text(path, patched);
  expect_error(read_records(path, ResponseQuantity::kAcceleration), {"hit.npy", "shape (2, 512)"});
  write_text(folder / "hit.mat", "x");
  expect_error(read_records(folder / "hit.mat", ResponseQuantity::kAcceleration),
               {"hit.mat", "unknown extension '.mat'"});
  expect_error(read_records(folder / "hit.h5", ResponseQuantity::kAcceleration),
               {"hit.h5", "--posture"});
}

TEST(RecordIo, PyfrfNpyFilesRead) {
  auto r = read_record_npy(testing::datasets_dir() / "pyfrf_impact_5hits" / "measurements_1.npy",
                           ResponseQuantity::kAcceleration);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->force.size(), 25600);
  EXPECT_EQ(r->sample_rate_hz, 25600.0);
  EXPECT_NEAR(r->force.maxCoeff(), 68.6, 0.05);  // README: peaks 68.6 N for the first record
}

TEST(FrfCsv, WritesTheInterfaceHeaderAndReadsBack) {
  testing::TemporaryFolder folder;
  Frf frf;
  frf.f_hz = Eigen::VectorXd::LinSpaced(5, 0.0, 4.0);
  frf.values = Eigen::VectorXcd::Constant(5, {1.5e-7, -2.25e-6});
  frf.coherence = Eigen::VectorXd::Constant(5, 0.97);
  frf.form = FrfForm::kMobility;
  frf.windows.exp_window_final_value = 0.05;
  frf.windows.exp_window_decay_per_s = 11.75;
  frf.windows.force_window_fraction = 0.125;
  frf.averages = 4;
  ASSERT_TRUE(write_frf_csv(folder / "frf.csv", frf));
  const std::string text = slurp(folder / "frf.csv");
  EXPECT_EQ(text.rfind("# redmill FRF\n# form = mobility\n# units = (m/s)/N\n", 0), 0u) << text;
  EXPECT_NE(text.find("\n# exp_window_decay_per_s = 11.75\nf_hz,re,im,coherence\n"),
            std::string::npos)
      << text;
  auto back = read_frf_csv_file(folder / "frf.csv");
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_TRUE(back->form_stated);
  EXPECT_TRUE(back->exp_window_decay_stated);
  EXPECT_EQ(back->frf.form, FrfForm::kMobility);
  EXPECT_EQ(back->frf.windows.exp_window_decay_per_s, 11.75);
  EXPECT_EQ(back->frf.windows.exp_window_final_value, 0.05);
  EXPECT_EQ(back->frf.windows.force_window_fraction, 0.125);
  EXPECT_EQ(back->frf.averages, 4);
  EXPECT_EQ(back->frf.values, frf.values);
  EXPECT_EQ(back->frf.coherence, frf.coherence);
  EXPECT_EQ(back->frf.f_hz, frf.f_hz);
  // The stated form wins over the caller's fallback.
  auto fallback = read_frf_csv(folder / "frf.csv", FrfForm::kAccelerance);
  ASSERT_TRUE(fallback) << fallback.error().message;
  EXPECT_EQ(fallback->form, FrfForm::kMobility);
}

TEST(FrfCsv, FilesWithoutHeaderLinesStillRead) {
  testing::TemporaryFolder folder;
  write_text(folder / "old.csv", "f_hz,re,im,coherence\n1,2e-7,-3e-7,0.5\n2,1e-7,-4e-7,1\n");
  auto back = read_frf_csv_file(folder / "old.csv");
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_FALSE(back->form_stated);
  EXPECT_FALSE(back->exp_window_decay_stated);
  EXPECT_EQ(back->frf.windows.exp_window_decay_per_s, 0.0);
  ASSERT_EQ(back->frf.values.size(), 2);
  EXPECT_EQ(back->frf.values[1], std::complex<double>(1e-7, -4e-7));
  auto accelerance = read_frf_csv(folder / "old.csv", FrfForm::kAccelerance);
  ASSERT_TRUE(accelerance);
  EXPECT_EQ(accelerance->form, FrfForm::kAccelerance);
}

TEST(FrfCsv, BadHeaderLinesNameFileLineAndValue) {
  testing::TemporaryFolder folder;
  const std::string data = "f_hz,re,im,coherence\n1,2e-7,-3e-7,0.5\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"# form = transmissibility\n", "line 1: form = 'transmissibility'"},
      {"# form = receptance\n# units = mm/N\n", "line 2: units = 'mm/N'"},
      {"# units = (m/s)/N\n", "units = '(m/s)/N' are not the SI units of receptance"},
      {"# exp_window_decay_per_s = -3\n", "exp_window_decay_per_s = '-3'"},
      {"# estimator = H3\n", "estimator = 'H3'"},
  };
  for (const auto& [head, expected] : cases) {
    write_text(folder / "bad.csv", head + data);
    auto back = read_frf_csv_file(folder / "bad.csv");
    ASSERT_FALSE(back) << head;
    EXPECT_NE(back.error().message.find("bad.csv"), std::string::npos) << back.error().message;
    EXPECT_NE(back.error().message.find(expected), std::string::npos) << back.error().message;
  }
}

// UFF 58: write -> read is exact to the written precision.
TEST(Uff58, RecordRoundTripAsciiAndBinary) {
  testing::TemporaryFolder folder;
  const auto record = small_record();
  for (bool binary : {false, true}) {
    for (bool double_precision : {true, false}) {
      const fs::path path =
          folder / (std::string(binary ? "b" : "a") + (double_precision ? "d" : "s") + ".uff");
      UffWriteOptions options;
      options.binary = binary;
      ASSERT_TRUE(write_uff58(path, uff_functions_from_record(record, double_precision), options));
      auto read = read_records(path, ResponseQuantity::kAcceleration);
      ASSERT_TRUE(read) << read.error().message;
      ASSERT_EQ(read->size(), 1u);
      const ImpactRecord& r = (*read)[0];
      EXPECT_EQ(r.excitation_direction, Direction::kY);
      EXPECT_EQ(r.response_quantity, ResponseQuantity::kAcceleration);
      // Increment written as E13.5 (6 significant digits): 1/4096 s = 2.44141E-04.
      EXPECT_NEAR(r.sample_rate_hz, 4096.0, 4096.0 * 5e-6);
      for (Eigen::Index k = 0; k < record.force.size(); ++k) {
        for (auto [got, want] : {std::pair{r.force[k], record.force[k]},
                                 std::pair{r.response[k], record.response[k]}}) {
          if (binary && double_precision) {
            ASSERT_EQ(got, want);
          } else if (binary) {
            ASSERT_EQ(got, static_cast<double>(static_cast<float>(want)));
          } else {
            // E20.12: 13 significant digits; E13.5: 6.
            const double tolerance = double_precision ? 5e-13 : 5e-6;
            ASSERT_LE(std::abs(got - want), tolerance * std::abs(want) + 1e-300) << k;
          }
        }
      }
    }
  }
}

TEST(Uff58, FrfRoundTripAsciiAndBinary) {
  testing::TemporaryFolder folder;
  Frf frf;
  const int n = 301;
  frf.f_hz = Eigen::VectorXd::LinSpaced(n, 1.0, 301.0);
  frf.values.resize(n);
  frf.coherence.resize(n);
  const auto system = testing::two_dof_system();
  for (int k = 0; k < n; ++k) {
    frf.values[k] = system.receptance({0.0, 2.0 * M_PI * frf.f_hz[k]});
    frf.coherence[k] = 0.9 + 0.1 * std::cos(k);
  }
  frf.response_direction = frf.excitation_direction = Direction::kX;
  frf.windows = {0.25, 0.05, 7.5};
  for (bool binary : {false, true}) {
    const fs::path path = folder / (binary ? "frf_b.uff" : "frf_a.unv");
    UffWriteOptions options;
    options.binary = binary;
    ASSERT_TRUE(write_uff58(path, uff_functions_from_frf(frf), options));
    auto functions = read_uff58(path);
    ASSERT_TRUE(functions) << functions.error().message;
    ASSERT_EQ(functions->size(), 2u);
    auto back = frf_from_uff_functions(*functions, path.string());
    ASSERT_TRUE(back) << back.error().message;
    EXPECT_EQ(back->form, FrfForm::kReceptance);
    EXPECT_EQ(back->windows.exp_window_decay_per_s, frf.windows.exp_window_decay_per_s);
    EXPECT_EQ(back->windows.exp_window_final_value, frf.windows.exp_window_final_value);
    EXPECT_EQ(back->windows.force_window_fraction, frf.windows.force_window_fraction);
    ASSERT_TRUE(uff_frf_windows((*functions)[0]).has_value());
    ASSERT_EQ(back->values.size(), n);
    ASSERT_EQ(back->coherence.size(), n);
    for (int k = 0; k < n; ++k) {
      EXPECT_NEAR(back->f_hz[k], frf.f_hz[k], 1e-9);
      if (binary) {
        ASSERT_EQ(back->values[k], frf.values[k]);
        ASSERT_EQ(back->coherence[k], frf.coherence[k]);
      } else {
        ASSERT_LE(std::abs(back->values[k].real() - frf.values[k].real()),
                  5e-13 * std::abs(frf.values[k].real()));
        ASSERT_LE(std::abs(back->values[k].imag() - frf.values[k].imag()),
                  5e-13 * std::abs(frf.values[k].imag()));
        ASSERT_LE(std::abs(back->coherence[k] - frf.coherence[k]), 5e-13);
      }
    }
  }
}

TEST(Uff58, BadRecordNamesFileRecordAndLine) {
  testing::TemporaryFolder folder;
  const fs::path path = folder / "hits.uff";
  ASSERT_TRUE(write_uff58(path, uff_functions_from_record(small_record())));
  const std::string text = slurp(path);
  // Break a value in the second dataset's data (record 12).
  std::string broken = text;
  const std::size_t second = broken.find("    -1\n    58\n", 10);
  ASSERT_NE(second, std::string::npos);
  std::size_t line_start = second;
  for (int k = 0; k < 14; ++k) line_start = broken.find('\n', line_start) + 1;  // 2 + 11 + 1
  broken.replace(line_start + 5, 3, "x.y");
  write_text(path, broken);
  auto r = read_uff58(path);
  ASSERT_FALSE(r);
  const int expected_line =
      static_cast<int>(std::count(broken.begin(), broken.begin() + line_start, '\n')) + 1;
  EXPECT_NE(r.error().message.find("hits.uff: record 2"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("line " + std::to_string(expected_line)), std::string::npos)
      << r.error().message;
  // A count that disagrees with the data.
  broken = text;
  const std::size_t r7 = broken.find("         4       512");
  ASSERT_NE(r7, std::string::npos);
  broken.replace(r7, 20, "         4       513");
  write_text(path, broken);
  r = read_uff58(path);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("record 1"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("513"), std::string::npos) << r.error().message;
  // A bad ordinate data type in record 7.
  broken = text;
  broken.replace(r7, 20, "         9       512");
  write_text(path, broken);
  r = read_uff58(path);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("record 7 field 1"), std::string::npos) << r.error().message;
  // Truncated binary data.
  UffWriteOptions binary;
  binary.binary = true;
  ASSERT_TRUE(write_uff58(path, uff_functions_from_record(small_record()), binary));
  const std::string bytes = slurp(path);
  write_text(path, bytes.substr(0, bytes.size() / 3));
  r = read_uff58(path);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("binary data"), std::string::npos) << r.error().message;
}

}  // namespace
}  // namespace redmill
