// docs/interface.md against the command line that is really registered: every command needs a
// section (a heading naming `redmill <command path>`), and every option of the command must
// appear as `--flag` in that section (positionals in backticks). An option-table row of a
// command's section that names a flag the command does not have is reported too (a stale doc).
// The registered interface comes from the hidden `redmill --list-interface`.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/program_run.hpp"
#include "tests/support/test_support.hpp"
#include "tests/tools/interface_doc.hpp"

namespace {

using redmill::testing::joined;
using redmill::testing::Section;
using redmill::testing::sections_of;
using redmill::testing::slurp;

struct Registered {
  std::vector<std::string> commands;                        // "redmill kin fk", in order
  std::map<std::string, std::vector<std::string>> options;  // command -> "--robot", ...
  std::map<std::string, std::vector<std::string>> positionals;
};

Registered parse_listing(const std::string& text) {
  Registered r;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string kind, word;
    std::vector<std::string> rest;
    words >> kind;
    while (words >> word) rest.push_back(word);
    if (rest.empty()) continue;
    std::string path;
    const std::size_t path_words = kind == "command" ? rest.size() : rest.size() - 1;
    for (std::size_t i = 0; i < path_words; ++i) path += (i ? " " : "") + rest[i];
    if (kind == "command") r.commands.push_back(path);
    if (kind == "option") r.options[path].push_back(rest.back());
    if (kind == "positional") r.positionals[path].push_back(rest.back());
  }
  return r;
}

bool mentions_flag(const std::string& text, const std::string& flag) {
  const std::regex pattern("(^|[^A-Za-z0-9_-])" + flag + "([^A-Za-z0-9_-]|$)");
  return std::regex_search(text, pattern);
}

bool mentions_positional(const std::string& text, const std::string& name) {
  const std::regex pattern("`[^`\\n]*\\b" + name + "\\b[^`\\n]*`", std::regex::icase);
  return std::regex_search(text, pattern);
}

// Every complaint, one per line; empty when the doc covers the registered interface.
std::vector<std::string> check_doc(const Registered& registered, const std::string& markdown) {
  std::vector<std::string> problems;
  const auto sections = sections_of(markdown);
  std::map<std::string, const Section*> by_path;
  for (const auto& s : sections) {
    if (!s.path.empty() && !by_path.count(s.path)) by_path[s.path] = &s;
  }
  static const std::regex kFlag("--[A-Za-z0-9][A-Za-z0-9-]*");
  for (const auto& command : registered.commands) {
    const auto found = by_path.find(command);
    if (found == by_path.end()) {
      problems.push_back("no section for command '" + command + "' (a heading naming `" + command +
                         "`)");
      continue;
    }
    const std::string text = joined(found->second->lines);
    const auto options = registered.options.find(command);
    const std::vector<std::string> none;
    const auto& flags = options == registered.options.end() ? none : options->second;
    for (const auto& flag : flags) {
      if (!mentions_flag(text, flag)) {
        problems.push_back("section '" + command + "' does not mention option " + flag);
      }
    }
    if (const auto p = registered.positionals.find(command); p != registered.positionals.end()) {
      for (const auto& name : p->second) {
        if (!mentions_positional(text, name)) {
          problems.push_back("section '" + command + "' does not name the positional argument `" +
                             name + "`");
        }
      }
    }
    // Option tables: a row whose first cell names a flag documents an option of this command.
    const std::set<std::string> known(flags.begin(), flags.end());
    for (const auto& line : found->second->own_lines) {
      if (line.rfind("|", 0) != 0) continue;
      const std::size_t second_bar = line.find('|', 1);
      const std::string first_cell =
          line.substr(1, second_bar == std::string::npos ? std::string::npos : second_bar - 1);
      for (std::sregex_iterator it(first_cell.begin(), first_cell.end(), kFlag), end; it != end;
           ++it) {
        const std::string flag = it->str();
        if (flag != "--help" && !known.count(flag)) {
          problems.push_back("section '" + command + "' documents " + flag +
                             ", which the command does not have");
        }
      }
    }
  }
  return problems;
}

std::string run_listing() {
  const redmill::testing::TemporaryFolder folder;
  const auto listing = redmill::testing::run_redmill(folder.path(), {"--list-interface"});
  return listing.exit_code == 0 ? listing.out : std::string();
}

TEST(InterfaceDoc, EveryRegisteredCommandAndOptionIsDocumented) {
  const Registered registered = parse_listing(run_listing());
  // The listing itself: the commands this project has had from the start are there.
  for (const char* command : {"redmill", "redmill frf", "redmill kin sweep", "redmill optimize"}) {
    EXPECT_NE(std::find(registered.commands.begin(), registered.commands.end(), command),
              registered.commands.end())
        << command << " missing from redmill --list-interface";
  }
  const auto doc_path = redmill::testing::source_dir() / "docs" / "interface.md";
  const std::string doc = slurp(doc_path);
  ASSERT_FALSE(doc.empty()) << doc_path << ": missing or empty";
  const auto problems = check_doc(registered, doc);
  std::string report;
  for (const auto& p : problems) report += "docs/interface.md: " + p + "\n";
  EXPECT_TRUE(problems.empty()) << report;
}

// The checker itself finds what is missing or stale.
TEST(InterfaceDoc, CheckerNamesMissingCommandsAndOptions) {
  const Registered registered = parse_listing(
      "command redmill\noption redmill --version\ncommand redmill kin\ncommand redmill kin fk\n"
      "option redmill kin fk --robot\noption redmill kin fk --q-deg\n"
      "command redmill campaign summary\npositional redmill campaign summary file\n");
  const std::string complete =
      "# `redmill` (global options)\n`--version`\n## redmill kin\n### `redmill kin fk`\n"
      "| option | meaning |\n|---|---|\n| `--robot R` | robot |\n| `--q-deg` | joints |\n"
      "## `redmill campaign summary FILE`\n";
  EXPECT_TRUE(check_doc(registered, complete).empty());

  // --q-deg only in another command's section; the positional not named at all.
  const std::string missing =
      "# `redmill` (global options)\n`--version`\n## redmill kin\n### `redmill kin fk`\n"
      "`--robot`\n### redmill kin ik\n`--q-deg`\n## `redmill campaign summary`\n";
  const auto problems = check_doc(registered, missing);
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_EQ(problems[0], "section 'redmill kin fk' does not mention option --q-deg");
  EXPECT_EQ(problems[1],
            "section 'redmill campaign summary' does not name the positional argument `file`");

  const std::string stale_and_absent =
      "# `redmill` (global options)\n`--version`\n## redmill kin\n"
      "| `--robot` | |\n| `--q-deg` | |\n| `--pose` | stale |\n"
      "```\n### redmill kin fk\n```\n## `redmill campaign summary FILE`\n";
  const auto more = check_doc(registered, stale_and_absent);
  ASSERT_EQ(more.size(), 4u);
  EXPECT_EQ(more[0], "section 'redmill kin' documents --robot, which the command does not have");
  EXPECT_EQ(more[2], "section 'redmill kin' documents --pose, which the command does not have");
  EXPECT_EQ(more[3], "no section for command 'redmill kin fk' (a heading naming `redmill kin fk`)");
  // --- a flag must not match a longer one
  EXPECT_FALSE(mentions_flag("use --q-degrees", "--q-deg"));
  EXPECT_TRUE(mentions_flag("(`--q-deg`)", "--q-deg"));
}

}  // namespace
