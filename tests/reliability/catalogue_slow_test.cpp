// The bad-input and fault catalogue of issue 15, re-run for counts: a broad set of cases over
// every subcommand (the issue's classes 1-10 and `kin ik` without limits, several values each),
// each run against the built executable and classified:
//   crash       a signal ended it (other than a signal the case delivers on purpose)
//   hang        still running after the timeout
//   data loss   the previous output changed or vanished on a failed run, or a temporary was left
//   nonsense    exit 0 where the input is bad, or NaN/inf/null in an output of exit 0, or a
//               damaged file read as different data
//   misleading  a failed run whose stderr is not one line naming the input
//   handled     everything else
// It prints the counts and asserts 0 in every bad class.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <random>
#include <regex>
#include <string>
#include <utility>
#include <vector>

#include "tests/reliability/run_redmill.hpp"
#include "tests/reliability/slot_job.hpp"
#include "tests/reliability/small_campaign.hpp"
#include "tests/support/test_support.hpp"

namespace redmill::reliability {
namespace {

namespace fs = std::filesystem;
using redmill::testing::TemporaryFolder;

constexpr const char* kCut =
    "radial_depth_mm = 6.0\nspindle_rpm = 5000\naxial_depth_mm = 0.2\nfeed_per_tooth_mm = 0.008\n";
const std::string kJob = two_mode_job(
    kCut, "[lobes]\nrpm_min = 4000\nrpm_max = 8000\nrpm_points = 4\ndepth_max_mm = 2.0\n");

enum class Verdict { kHandled, kCrash, kHang, kDataLoss, kNonsense, kMisleading };
const char* to_string(Verdict v) {
  switch (v) {
    case Verdict::kHandled:
      return "handled";
    case Verdict::kCrash:
      return "crash";
    case Verdict::kHang:
      return "hang";
    case Verdict::kDataLoss:
      return "data loss";
    case Verdict::kNonsense:
      return "nonsense";
    case Verdict::kMisleading:
      return "misleading";
  }
  return "?";
}

struct Case {
  Case(std::string klass_, std::vector<std::string> args_, std::string names_,
       std::map<std::string, std::string> files_ = {}, std::string output_ = {})
      : klass(std::move(klass_)),
        args(std::move(args_)),
        names(std::move(names_)),
        files(std::move(files_)),
        output(std::move(output_)) {}
  std::string klass;                         // the issue's class
  std::vector<std::string> args;             // redmill ARGS
  std::string names;                         // what a failure's one line must mention
  std::map<std::string, std::string> files;  // inputs written first (name -> bytes)
  std::string output;               // pre-filled with "previous"; intact after a failed run
  bool must_fail = true;            // bad input: exit 0 is nonsense
  std::vector<std::string> strace;  // fault injection
  int expect_signal = 0;            // the case delivers this signal (an interrupt)
  std::string note;                 // what was changed, for the report
  std::string kept;                 // an existing file that a failed run must leave as it was
  std::string baseline;             // exit 0 must print exactly this (a flip in unused bytes)
  bool baseline_set = false;
};

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

bool has_non_number(const std::string& text) {
  static const std::regex token(R"((^|[^A-Za-z_])(nan|-nan|inf|-inf|infinity|null)([^A-Za-z_]|$))",
                                std::regex::icase);
  return std::regex_search(text, token);
}

class Catalogue {
 public:
  explicit Catalogue(const fs::path& dir) : dir_(dir) {}
  std::vector<Case> cases;
  std::map<Verdict, int> counts;
  std::vector<std::string> bad;

  void run_all() {
    for (const auto& c : cases) {
      const Verdict v = run(c);
      ++counts[v];
      if (v != Verdict::kHandled) {
        std::string line = std::string(to_string(v)) + " [" + c.klass + "] redmill";
        for (const auto& a : c.args) line += " " + a;
        bad.push_back(line + (c.note.empty() ? "" : " {" + c.note + "}") + " -> " + last_);
      }
    }
  }

 private:
  Verdict run(const Case& c) {
    for (const auto& [name, bytes] : c.files) write_file(dir_ / name, bytes);
    if (!c.output.empty()) write_file(dir_ / c.output, "previous");
    const std::string kept = c.kept.empty() ? std::string() : slurp(dir_ / c.kept);
    const ProgramRun r = run_redmill(dir_, c.args, c.strace, 120.0);
    last_ = describe(r);
    Verdict v = classify(c, r);
    if (v == Verdict::kHandled && (r.signal != 0 || r.exit_code != 0) && !c.kept.empty() &&
        slurp(dir_ / c.kept) != kept) {
      v = Verdict::kDataLoss;
    }
    for (const auto& t : temporaries_in(dir_)) {
      if (v == Verdict::kHandled) v = Verdict::kDataLoss;
      last_ += " (left " + t.filename().string() + ")";
      fs::remove_all(t);
    }
    if (!c.output.empty()) fs::remove_all(dir_ / c.output);
    return v;
  }

  Verdict classify(const Case& c, const ProgramRun& r) {
    if (r.timed_out) return Verdict::kHang;
    if (r.signal != 0 && r.signal != c.expect_signal) return Verdict::kCrash;
    const bool failed = r.signal != 0 || r.exit_code != 0;
    if (failed && !c.output.empty()) {
      std::error_code ec;
      if (!fs::is_regular_file(dir_ / c.output, ec) || slurp(dir_ / c.output) != "previous") {
        return Verdict::kDataLoss;
      }
    }
    if (r.signal != 0) return Verdict::kHandled;  // the delivered signal, nothing lost
    if (!failed) {
      if (c.must_fail) return Verdict::kNonsense;
      if (c.baseline_set && r.out != c.baseline) return Verdict::kNonsense;
      std::string written;
      std::error_code ec;
      if (!c.output.empty() && fs::is_regular_file(dir_ / c.output, ec)) {
        written = slurp(dir_ / c.output);
      }
      if (has_non_number(r.out) || has_non_number(written)) return Verdict::kNonsense;
      return Verdict::kHandled;
    }
    if (!is_one_line_naming(r.err, c.names)) return Verdict::kMisleading;
    return Verdict::kHandled;
  }

  fs::path dir_;
  std::string last_;
};

std::string num(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.12g", value);
  return text;
}

std::vector<std::string> with(std::vector<std::string> args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

TEST(Catalogue, EveryCaseIsHandled) {
  TemporaryFolder base;
  const fs::path d = base.path();
  const fs::path cell = redmill::testing::datasets_dir() / "paper_cell";
  const std::string robot = (cell / "robot.toml").string();
  const std::string slots = (cell / "slots.csv").string();
  // Fixtures: a small campaign, its processed copy, a map, an FRF, a hit, a plan.
  ASSERT_TRUE(small_processed_campaign(d, "20", "m.h5"));
  ASSERT_EQ(run_redmill(d, {"campaign", "export", "c.h5", "--out", "records"}).exit_code, 0);
  std::string frf = "f_hz,re,im,coherence\n";
  for (int n = 0; n < 200; ++n) {
    const double f = 100.0 + 5.0 * n, r = f / 400.0;
    const double den = (1 - r * r) * (1 - r * r) + 0.0064 * r * r;
    frf +=
        num(f) + "," + num(1e-7 * (1 - r * r) / den) + "," + num(-1e-7 * 0.08 * r / den) + ",1\n";
  }
  write_file(d / "frf.csv", frf);
  std::string hit = "time_s,force_N,response\n";
  for (int n = 0; n < 512; ++n) {
    hit += num(n / 10240.0) + "," + (n == 5 ? "100" : "0") + "," +
           num(n > 5 ? 0.01 * std::exp(-0.01 * n) * std::sin(0.3 * n) : 0.0) + "\n";
  }
  write_file(d / "hit.csv", hit);
  const std::string opt_job = "robot = \"" + robot + "\"\nmap = \"m.h5\"\n[path]\ncl_file = \"" +
                              slots + "\"\n" + slot_cut(kCut) +
                              "[gamma]\nmin_deg = -20\nmax_deg = 20\nstep_deg = 10\n";
  write_file(d / "opt.toml", opt_job);
  ASSERT_EQ(
      run_redmill(d, {"optimize", "--job", "opt.toml", "--out", "plan", "--no-plots"}).exit_code,
      0);

  Catalogue cat(d);
  auto& cases = cat.cases;
  auto job_case = [&](const std::string& klass, const std::string& command, const std::string& from,
                      const std::string& to, const std::string& names,
                      std::vector<std::string> extra = {}) {
    Case c{klass, with({command, "--job", "bad.toml"}, extra), names.empty() ? "bad.toml" : names};
    c.files["bad.toml"] = replaced(kJob, from, to);
    c.note = to;
    if (command == "lobes") c.args = with(c.args, {"--out", "out.csv"}), c.output = "out.csv";
    if (command != "lobes") c.args = with(c.args, {"--out", "out.json"}), c.output = "out.json";
    cases.push_back(c);
  };

  // 2. Unit slips and overflowing cuts, in every command that solves a cut; plus nan, inf, text.
  const std::vector<std::pair<std::string, std::vector<std::string>>> keys = {
      {"stiffness_n_per_m = 5.0e6", {"5.0", "1e300", "nan", "-5e6", "inf"}},
      {"kt_n_per_mm2 = 1661.8", {"1.6618e9", "nan", "-1", "inf", "\"x\""}},
      {"kr_n_per_mm2 = 1240.8", {"1.2408e9", "nan", "-inf"}},
      {"axial_depth_mm = 0.2", {"1e6", "1e300", "nan", "-1", "inf"}},
      {"spindle_rpm = 5000", {"1e300", "1e-300", "nan", "-5000", "0", "inf"}},
      {"feed_per_tooth_mm = 0.008", {"1e300", "nan", "-0.008", "inf"}},
      {"diameter_mm = 6.0", {"inf", "nan", "0", "-6", "1e300"}},
      {"teeth = 3", {"0", "-3", "1e9", "2.5", "\"three\""}},
      {"f_hz = 250.0", {"1e300", "nan", "0", "-250", "1e6"}},
      {"zeta = 0.04", {"nan", "-0.04", "2", "inf"}},
      {"radial_depth_mm = 6.0", {"nan", "-6", "60", "inf"}},
  };
  for (const std::string command : {"stability", "dri", "lobes"}) {
    for (const auto& [line, values] : keys) {
      const std::string key = line.substr(0, line.find(' '));
      for (const auto& v : values) {
        job_case("2 overflow / unit slip", command, line, key + " = " + v, "bad.toml");
      }
    }
  }
  for (const std::string v : {"1e300", "1e6", "nan", "-1"}) {
    job_case("2 overflow / unit slip", "lobes", "depth_max_mm = 2.0", "depth_max_mm = " + v,
             "bad.toml");
    // A huge search cap is a legal, if slow-to-bracket, search: it must give finite depths.
    cases.back().must_fail = v == "-1" || v == "nan";
  }

  // 6. Unbounded work: every cap, several values.
  for (const std::string v : {"1000000", "50000", "1e9"}) {
    job_case("6 unbounded work", "lobes", "rpm_points = 4", "rpm_points = " + v, "bad.toml");
  }
  for (const std::string v : {"3000", "1000", "500"}) {
    for (const std::string command : {"stability", "dri", "lobes"}) {
      job_case("6 unbounded work", command, "[lobes]",
               "[sdm]\nsteps = " + v + "\nsolver = \"dense\"\n[lobes]", "bad.toml");
    }
  }
  for (const std::string f : {"50000.0", "40000.0"}) {
    for (const std::string rpm : {"500", "4000"}) {
      job_case("6 unbounded work", "lobes", "rpm_min = 4000", "rpm_min = " + rpm, "bad.toml");
      cases.back().files["bad.toml"] =
          replaced(replaced(replaced(replaced(kJob, "f_hz = 250.0", "f_hz = " + f), "f_hz = 250.0",
                                     "f_hz = " + f),
                            "rpm_points = 4", "rpm_points = 400"),
                   "rpm_min = 4000", "rpm_min = " + rpm);
    }
  }
  for (const std::string v : {"1000000", "5000", "1e9"}) {
    job_case("6 unbounded work", "dri", "[lobes]", "[dri]\nrevolutions = " + v + "\n[lobes]",
             "bad.toml");
    cases.push_back(
        {"6 unbounded work", {"dri", "--job", "job.toml", "--revolutions", v}, "--revolutions"});
    cases.back().files["job.toml"] = kJob;
  }
  for (const std::string v : {"400", "300", "1000"}) {
    cases.push_back({"6 unbounded work",
                     {"fit", "--frf", "frf.csv", "--max-order", v, "--out", "out.json"},
                     "--max-order",
                     {},
                     "out.json"});
    cases.push_back({"6 unbounded work",
                     {"campaign", "process", "c.h5", "--out", "out.h5", "--max-order", v},
                     "--max-order",
                     {},
                     "out.h5"});
  }
  for (const std::string v : {"1000000", "100000", "-5"}) {
    cases.push_back({"6 unbounded work",
                     {"map", "build", "--campaign", "p.h5", "--out", "out.h5", "--method", "gp",
                      "--gp-restarts", v},
                     "--gp-restarts",
                     {},
                     "out.h5"});
    cases.push_back({"6 unbounded work",
                     {"campaign", "generate", "--out", "out.h5", "--hits", v},
                     "--hits",
                     {},
                     "out.h5"});
  }
  for (const std::string v : {"1e-5", "1e-4", "0", "-1", "nan"}) {
    cases.push_back({"6 unbounded work",
                     {"map", "gamma-plot", "--map", "m.h5", "--robot", robot, "--point-mm",
                      "935,-95,121.2", "--gamma-step-deg", v, "--out", "out.csv"},
                     "gamma",
                     {},
                     "out.csv"});
  }

  // 7. dri's former crashes.
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"[lobes]", "[dri]\nrevolutions = 1e9\n[lobes]"},
           {"[lobes]", "[dri]\nrevolutions = 1000000000\n[lobes]"},
           {"[lobes]", "[dri]\nsamples_per_tooth_period = 1000000000\n[lobes]"},
           {"[lobes]", "[dri]\nsamples_per_tooth_period = 0\n[lobes]"},
           {"diameter_mm = 6.0", "diameter_mm = inf"},
           {"spindle_rpm = 5000", "spindle_rpm = 1e-300"}}) {
    job_case("7 dri crash", "dri", from, to, "bad.toml");
  }

  // 8. Exit 0 on nothing done.
  for (const std::string q : {"0,0,nan,0,0,0", "0,0,inf,0,0,0", "0,0,0", "a,b,c,d,e,f"}) {
    cases.push_back(
        {"8 nothing done", {"map", "predict", "--map", "m.h5", "--q-deg", q}, "--q-deg"});
  }
  // p = 1e300 is the nearest-sample map (nothing_done_test): it must build; the others not.
  for (const std::string p : {"1e300", "nan", "-1", "0"}) {
    cases.push_back(
        {"8 nothing done",
         {"map", "build", "--campaign", "p.h5", "--out", "out.h5", "--method", "idw", "--power", p},
         "--power",
         {},
         "out.h5"});
    cases.back().must_fail = p != "1e300";
  }
  {
    std::string manifest = slurp(d / "records" / "manifest.csv");
    const auto header_end = manifest.find('\n');
    const std::string header = manifest.substr(0, header_end);
    std::vector<std::string> columns;
    for (std::size_t at = 0; at <= header.size();) {
      const auto comma = header.find(',', at);
      columns.push_back(
          header.substr(at, comma == std::string::npos ? std::string::npos : comma - at));
      if (comma == std::string::npos) break;
      at = comma + 1;
    }
    // Replace one cell of the first data row, in a copy of the manifest beside the records.
    auto with_cell = [&](const std::string& column, const std::string& value) {
      std::string text = manifest;
      std::size_t index = 0;
      while (index < columns.size() && columns[index] != column) ++index;
      if (index == columns.size()) return std::string();
      std::size_t at = header_end + 1;
      for (std::size_t k = 0; k < index; ++k) at = text.find(',', at) + 1;
      const auto end = text.find_first_of(",\n", at);
      text.replace(at, end - at, value);
      return text;
    };
    for (const auto& [column, values] :
         std::vector<std::pair<std::string, std::vector<std::string>>>{
             {"q1_deg", {"nan", "inf", "1e300", "x"}},
             {"q3_deg", {"nan", "-inf"}},
             {"sampling_hz", {"nan", "0", "-1", "1e300"}},
             {"pretrigger_samples", {"1000000000", "-1", "nan"}},
             {"force_sensitivity_mv_per_n", {"nan", "0", "-1"}},
             {"hit_direction", {"w", ""}}}) {
      for (const auto& v : values) {
        const std::string text = with_cell(column, v);
        if (text.empty()) continue;
        Case c{"8 nothing done / 10 messages",
               {"campaign", "import", "--manifest", "records/bad.csv", "--robot",
                "records/robot.toml", "--force", "--out", "out.h5"},
               "bad.csv"};
        c.files["records/bad.csv"] = text;
        c.output = "out.h5";
        cases.push_back(c);
      }
    }
  }

  // 9. Silently reinterpreted options.
  cases.push_back({"9 reinterpreted",
                   {"map", "build", "--campaign", "p.h5", "--out", "out.h5", "--method", "kriging"},
                   "kriging",
                   {},
                   "out.h5"});
  cases.push_back(
      {"9 reinterpreted", {"map", "validate", "--map", "m.h5", "--method", "kriging"}, "kriging"});
  for (const std::string v : {"1,2", "1,2,3,4", "nan,0,0", ""}) {
    cases.push_back(
        {"9 reinterpreted", {"dri", "--job", "job.toml", "--runout-um", v}, "--runout-um"});
    cases.back().files["job.toml"] = kJob;
  }
  for (const std::string v : {"nan", "inf", "-inf"}) {
    cases.push_back({"9 reinterpreted",
                     {"dri", "--job", "job.toml", "--eccentricity-um", v},
                     "--eccentricity-um"});
    cases.back().files["job.toml"] = kJob;
    cases.push_back({"9 reinterpreted",
                     {"dri", "--job", "job.toml", "--runout-phase-deg", v},
                     "--runout-phase-deg"});
    cases.back().files["job.toml"] = kJob;
  }
  for (const std::string v : {"-1", "0", "nan", "2"}) {
    cases.push_back({"9 reinterpreted",
                     {"campaign", "process", "c.h5", "--out", "out.h5", "--exp-window", v},
                     "--exp-window",
                     {},
                     "out.h5"});
  }
  for (const std::string v : {"-5", "1e30", "x"}) {
    cases.push_back(
        {"9 reinterpreted", {"map", "validate", "--map", "m.h5", "--seed", v}, "--seed"});
    cases.push_back({"9 reinterpreted",
                     {"campaign", "generate", "--out", "out.h5", "--seed", v},
                     "--seed",
                     {},
                     "out.h5"});
  }
  for (const std::string v : {"frf.xlsx", "frf.json", "frf"}) {
    cases.push_back({"9 reinterpreted", {"frf", "--input", "hit.csv", "--out", v}, "--out"});
  }
  for (const std::string v : {"lsqr", "LSCE2"}) {
    cases.push_back({"9 reinterpreted", {"fit", "--frf", "frf.csv", "--method", v}, v});
  }
  for (const std::string v : {"H3", "h"}) {
    cases.push_back({"9 reinterpreted",
                     {"campaign", "process", "c.h5", "--out", "out.h5", "--estimator", v},
                     "--estimator",
                     {},
                     "out.h5"});
  }
  // kin ik: a pose whose bottom row is not 0 0 0 1, or that is not 16 numbers.
  for (const std::string pose :
       {"1,0,0,900,0,1,0,0,0,0,1,1000,0,0,0,2", "1,0,0,900,0,1,0,0,0,0,1,1000,1,0,0,1",
        "1,0,0,900,0,1,0,0,0,0,1,1000,0,0,0", "1,0,0,900,0,1,0,0,0,0,1,1000,0,0,0,nan",
        "2,0,0,900,0,1,0,0,0,0,1,1000,0,0,0,1"}) {
    cases.push_back({"9 reinterpreted", {"kin", "ik", "--robot", robot, "--pose", pose}, "--pose"});
  }
  for (const std::string q : {"0,0,nan,0,0,0", "0,0,0,0,0", "0,0,0,0,0,inf"}) {
    cases.push_back({"9 reinterpreted", {"kin", "fk", "--robot", robot, "--q-deg", q}, "--q-deg"});
  }

  // kin ik on a robot without [limits]: each branch once (the case must finish, handled).
  {
    std::string no_limits = slurp(cell / "robot.toml");
    const auto at = no_limits.find("[limits]");
    if (at != std::string::npos) {
      const auto next = no_limits.find("\n[", at + 1);
      no_limits.erase(at, next == std::string::npos ? std::string::npos : next + 1 - at);
    }
    for (const std::string pose :
         {"0,0,1,900,0,1,0,0,-1,0,0,1000,0,0,0,1", "1,0,0,800,0,1,0,100,0,0,1,900,0,0,0,1"}) {
      Case c{"kin ik without limits",
             {"kin", "ik", "--robot", "free.toml", "--pose", pose, "--out", "out.json"},
             "free.toml"};
      c.files["free.toml"] = no_limits;
      c.must_fail = false;
      cases.push_back(c);
    }
  }

  // 10. Messages: bad files of every reader.
  const std::string npy_header = std::string("\x93NUMPY\x01\x00", 8);
  auto npy = [&](const std::string& dict) {
    std::string h = dict;
    while ((10 + h.size() + 1) % 64 != 0) h += ' ';
    h += '\n';
    const auto len = static_cast<unsigned>(h.size());
    return npy_header + std::string(1, static_cast<char>(len & 0xff)) +
           std::string(1, static_cast<char>(len >> 8)) + h + std::string(64, '\0');
  };
  const std::map<std::string, std::string> bad_files = {
      {"huge.npy",
       npy("{'descr': '<f8', 'fortran_order': False, 'shape': (3, 9223372036854775807), }")},
      {"neg.npy", npy("{'descr': '<f8', 'fortran_order': False, 'shape': (3, -4), }")},
      {"short.npy", npy("{'descr': '<f8', 'fortran_order': False, 'shape': (3, 1000), }")},
      {"missing.csv", replaced(hit, "\n0.000488", "\n0.000488,,\n0.0004")},
      {"text.csv", replaced(hit, "\n0.000488", "\nabc,1,2\n0.000488")},
      {"nan.csv", replaced(hit, "\n0.000488", "\nnan,1,2\n0.000488")},
      {"empty.csv", ""},
      {"header.csv", "time_s,force_N,response\n"},
      {"binary.csv", std::string("\x00\x01\x02\xff\xfe", 5)},
  };
  for (const auto& [name, bytes] : bad_files) {
    Case c{"10 messages", {"frf", "--input", name, "--out", "out.csv"}, name};
    c.files[name] = bytes;
    c.output = "out.csv";
    cases.push_back(c);
  }
  fs::create_directories(d / "folder.csv");
  fs::create_directories(d / "folder.h5");
  fs::create_directories(d / "folder.toml");
  for (const auto& [name, args] : std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"f_hz", {"fit", "--frf", "bad_frf.csv"}}}) {
    for (const std::string v : {"1e300", "nan", "-5", "inf"}) {
      Case c{"10 messages", args, "bad_frf.csv"};
      c.files["bad_frf.csv"] = replaced(frf, "\n100,", "\n" + v + ",");
      cases.push_back(c);
    }
  }
  for (const std::string urdf :
       {"<robot name='r'><link name='a'/></robot>", "<robot><joint/></robot>", "not xml", "",
        "<robot name='r'><link name='a'/><link name='b'/><joint name='j' type='revolute'><parent "
        "link='a'/><child link='b'/></joint></robot>"}) {
    Case c{
        "10 messages", {"kin", "fk", "--robot", "bad.urdf", "--q-deg", "0,0,0,0,0,0"}, "bad.urdf"};
    c.files["bad.urdf"] = urdf;
    cases.push_back(c);
  }

  // Every subcommand: missing input, a folder as input, an empty file, garbage, bad flags.
  struct Command {
    std::vector<std::string> prefix;  // up to the input
    std::string ext;                  // the input's kind
    std::vector<std::string> rest;    // after the input
  };
  const std::vector<Command> commands = {
      {{"campaign", "summary"}, ".h5", {}},
      {{"campaign", "process"}, ".h5", {"--out", "out.h5"}},
      {{"campaign", "export"}, ".h5", {"--out", "outdir"}},
      {{"campaign", "import", "--robot", "records/robot.toml", "--manifest"},
       ".csv",
       {"--out", "out.h5", "--force"}},
      {{"campaign", "import", "--input"}, ".csv", {"--out", "out.h5"}},
      {{"campaign", "design", "--robot", robot, "--path"},
       ".csv",
       {"--budget", "3", "--out", "out.csv"}},
      {{"campaign", "design", "--path", slots, "--budget", "3", "--out", "out.csv", "--robot"},
       ".toml",
       {}},
      {{"frf", "--input"}, ".csv", {"--out", "out.csv"}},
      {{"fit", "--frf"}, ".csv", {"--out", "out.json"}},
      {{"stability", "--job"}, ".toml", {}},
      {{"lobes", "--job"}, ".toml", {"--out", "out.csv"}},
      {{"dri", "--job"}, ".toml", {}},
      {{"optimize", "--out", "outdir", "--job"}, ".toml", {}},
      {{"placement", "--out", "outdir", "--job"}, ".toml", {}},
      {{"map", "build", "--campaign"}, ".h5", {"--out", "out.h5"}},
      {{"map", "predict", "--q-deg", "0,10,10,0,30,0", "--map"}, ".h5", {}},
      {{"map", "validate", "--map"}, ".h5", {}},
      {{"map", "gamma-plot", "--robot", robot, "--point-mm", "935,-95,121.2", "--map"}, ".h5", {}},
      {{"kin", "fk", "--q-deg", "0,0,0,0,0,0", "--robot"}, ".toml", {}},
      {{"kin", "ik", "--pose", "1,0,0,900,0,1,0,0,0,0,1,1000,0,0,0,1", "--robot"}, ".toml", {}},
      {{"kin", "sweep", "--point", "935,-95,121.2,0,0,1", "--robot"}, ".toml", {}},
      {{"export", "--format", "rapid", "--out", "out.mod", "--plan"}, "", {}},
  };
  std::mt19937_64 random(15);
  for (const auto& cmd : commands) {
    const std::string stem = "input" + cmd.ext;
    std::string garbage(300, '\0');
    for (auto& ch : garbage) ch = static_cast<char>(random());
    const std::vector<std::pair<std::string, std::string>> inputs = {
        {"absent" + cmd.ext, ""},
        {"folder" + (cmd.ext.empty() ? ".h5" : cmd.ext), ""},
        {"empty" + cmd.ext, "\x01"},
        {"garbage" + cmd.ext, garbage}};
    for (const auto& [name, bytes] : inputs) {
      Case c{"every subcommand: bad input file", with(with(cmd.prefix, {name}), cmd.rest), name};
      if (bytes == "\x01") c.files[name] = "";
      if (!bytes.empty() && bytes != "\x01") c.files[name] = bytes;
      cases.push_back(c);
    }
    // Command-line errors: one line, exit 2.
    Case unknown{"10 messages: command line",
                 with(with(cmd.prefix, {"x" + cmd.ext}), with(cmd.rest, {"--no-such-flag"})),
                 "--no-such-flag"};
    cases.push_back(unknown);
    Case missing{"10 messages: command line", cmd.prefix,
                 cmd.prefix.back().starts_with("--") ? cmd.prefix.back() : "file"};
    cases.push_back(missing);
  }

  // 1. Full disk: the N-th pwrite64 fails, for every HDF5 and text writer.
  if (have_strace()) {
    const std::vector<std::pair<std::vector<std::string>, std::string>> writers = {
        {{"campaign", "generate", "--points", "1", "--gamma-step-deg", "80", "--hits", "1",
          "--out"},
         "out.h5"},
        {{"campaign", "process", "c.h5", "--out"}, "out.h5"},
        {{"map", "build", "--campaign", "p.h5", "--method", "idw", "--out"}, "out.h5"},
        {{"lobes", "--job", "job.toml", "--out"}, "out.csv"},
        {{"stability", "--job", "job.toml", "--out"}, "out.json"},
        {{"fit", "--frf", "frf.csv", "--out"}, "out.json"},
        {{"frf", "--input", "hit.csv", "--out"}, "out.csv"},
    };
    // HDF5 writes with pwrite64 (at several points); a text output is the first write() of the
    // run (a later write() would be the error message on stderr).
    const auto hdf5 = [](const std::string& out) { return out.ends_with(".h5"); };
    for (const auto& [args, out] : writers) {
      for (int n : {1, 2, 5, 20}) {
        if (!hdf5(out) && n > 1) continue;
        const std::string call = hdf5(out) ? "pwrite64" : "write";
        Case c{"1 full disk", with(args, {out}), out};
        c.files["job.toml"] = kJob;
        c.output = out;
        c.must_fail = false;  // a writer with fewer writes than n succeeds
        c.strace = {"-e", "trace=" + call, "-e",
                    "inject=" + call + ":error=ENOSPC:when=" + std::to_string(n)};
        cases.push_back(c);
      }
    }
    // 4. Interrupts at several points of a write.
    for (const auto& [args, out] : writers) {
      for (const std::string signal : {"SIGINT", "SIGTERM"}) {
        for (int n : {1, 3}) {
          Case c{"4 interrupt", with(args, {out}), out};
          c.files["job.toml"] = kJob;
          c.output = out;
          c.must_fail = false;
          c.expect_signal = signal == "SIGINT" ? SIGINT : SIGTERM;
          // A signal at rename() comes after the rename: the new output is complete, so the
          // text writers are stopped at their first write() and at the fsync() before it.
          const std::string call = hdf5(out) ? "pwrite64" : n == 1 ? "write" : "fsync";
          c.strace = {"-e", "trace=" + call, "-e",
                      "inject=" + call + ":signal=" + signal +
                          ":when=" + std::to_string(hdf5(out) ? n : 1)};
          cases.push_back(c);
        }
      }
    }
    // 5. optimize's folder: a full disk and a kill while it is written.
    for (int n : {1, 4}) {
      Case c{"5 output folder",
             {"optimize", "--job", "opt.toml", "--out", "plan", "--no-plots"},
             "plan"};
      c.kept = "plan/summary.json";
      c.must_fail = false;
      c.strace = {"-e", "trace=pwrite64", "-e",
                  "inject=pwrite64:error=ENOSPC:when=" + std::to_string(n)};
      cases.push_back(c);
    }
  }

  // 3. Byte flips (a short run here; byte_flip_slow_test sweeps 20 seeds x 1/10/100 bytes).
  for (const auto& [file, reader] : std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"c.h5", {"campaign", "summary", "x.h5"}},
           {"p.h5", {"campaign", "summary", "x.h5"}},
           {"m.h5", {"map", "predict", "--map", "x.h5", "--q-deg", "0,10,10,0,30,0"}}}) {
    const std::string original = slurp(d / file);
    write_file(d / "x.h5", original);
    const ProgramRun intact = run_redmill(d, reader);
    ASSERT_EQ(intact.exit_code, 0) << describe(intact);
    for (int seed = 0; seed < 4; ++seed) {
      for (int bytes : {1, 10, 100}) {
        std::string copy = original;
        std::mt19937_64 flips(seed * 977u + bytes);
        for (int k = 0; k < bytes; ++k) {
          copy[flips() % copy.size()] ^= static_cast<char>(1 + flips() % 255);
        }
        Case c{"3 byte flip", reader, "x.h5"};
        c.files["x.h5"] = copy;
        c.must_fail = false;
        c.baseline = intact.out;
        c.baseline_set = true;
        cases.push_back(c);
      }
    }
  }

  cat.run_all();
  std::printf(
      "catalogue: %zu cases: %d handled, %d crash, %d hang, %d data loss, %d nonsense, "
      "%d misleading\n",
      cases.size(), cat.counts[Verdict::kHandled], cat.counts[Verdict::kCrash],
      cat.counts[Verdict::kHang], cat.counts[Verdict::kDataLoss], cat.counts[Verdict::kNonsense],
      cat.counts[Verdict::kMisleading]);
  for (const auto& line : cat.bad) std::printf("  %s\n", line.c_str());
  EXPECT_GE(cases.size(), 300u);
  EXPECT_EQ(cat.counts[Verdict::kCrash], 0);
  EXPECT_EQ(cat.counts[Verdict::kHang], 0);
  EXPECT_EQ(cat.counts[Verdict::kDataLoss], 0);
  EXPECT_EQ(cat.counts[Verdict::kNonsense], 0);
  EXPECT_EQ(cat.counts[Verdict::kMisleading], 0);
}

}  // namespace
}  // namespace redmill::reliability
