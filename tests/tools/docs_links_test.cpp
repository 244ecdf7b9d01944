// The repository reads on its own: every relative link of every markdown file resolves to a file
// or folder of the repository, and no file points at a document or folder outside it (the
// project's old design notes, or the shared folder the data were first copied from).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/test_support.hpp"

namespace {

namespace fs = std::filesystem;
using redmill::testing::slurp;

// Spelled in pieces so that this file does not contain what it looks for.
const std::vector<std::string>& outside_names() {
  static const std::vector<std::string> names = {
      std::string("DESIGN") + ".md", std::string("INTERFACE") + ".md", std::string("STYLE") + ".md",
      std::string("..") + "/shared", std::string("/work") + "/shared"};
  return names;
}

bool is_build_tree(const fs::path& folder) { return fs::exists(folder / "CMakeCache.txt"); }

bool is_text_file(const fs::path& file) {
  static const std::set<std::string> kText = {".md",   ".cpp",  ".hpp", ".h",   ".txt",  ".cmake",
                                              ".toml", ".sh",   ".py",  ".yml", ".yaml", ".in",
                                              ".json", ".urdf", ".cfg", ".gp",  ""};
  return kText.count(file.extension().string()) > 0;
}

// The repository's files, without .git, build trees and the demo's out/ folder.
std::vector<fs::path> repository_files(const fs::path& root) {
  std::vector<fs::path> files;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator();
       ++it) {
    const fs::path& p = it->path();
    if (it->is_directory()) {
      const std::string name = p.filename().string();
      if (name == ".git" || is_build_tree(p) || (p.parent_path() == root && name == "out")) {
        it.disable_recursion_pending();
      }
      continue;
    }
    if (it->is_regular_file()) files.push_back(p);
  }
  return files;
}

// "file:line: mentions NAME" for every mention of a name outside the repository.
std::vector<std::string> outside_references(const fs::path& root) {
  std::vector<std::string> found;
  for (const auto& file : repository_files(root)) {
    if (!is_text_file(file) || fs::file_size(file) > (4u << 20)) continue;
    const std::string text = slurp(file);
    if (text.find('\0') != std::string::npos) continue;  // binary
    std::istringstream lines(text);
    int number = 0;
    for (std::string line; std::getline(lines, line);) {
      ++number;
      for (const auto& name : outside_names()) {
        if (line.find(name) != std::string::npos) {
          found.push_back(fs::relative(file, root).string() + ":" + std::to_string(number) +
                          ": mentions " + name);
        }
      }
    }
  }
  return found;
}

// "file:line: link TARGET does not resolve" for every relative markdown link whose target is
// missing. Links inside code (fenced blocks, `inline`) are not links.
std::vector<std::string> broken_links(const fs::path& root) {
  std::vector<std::string> found;
  static const std::regex kLink(R"(\[[^\]]*\]\(([^)\s]+)(\s+"[^"]*")?\))");
  static const std::regex kInlineCode("`[^`]*`");
  static const std::regex kScheme("^[A-Za-z][A-Za-z0-9+.-]*:");
  for (const auto& file : repository_files(root)) {
    if (file.extension() != ".md") continue;
    std::istringstream lines(slurp(file));
    bool fenced = false;
    int number = 0;
    for (std::string line; std::getline(lines, line);) {
      ++number;
      if (line.find("```") != std::string::npos &&
          line.find_first_not_of(" \t") == line.find("```")) {
        fenced = !fenced;
        continue;
      }
      if (fenced) continue;
      const std::string prose = std::regex_replace(line, kInlineCode, "");
      for (std::sregex_iterator it(prose.begin(), prose.end(), kLink), end; it != end; ++it) {
        std::string target = (*it)[1].str();
        if (target.empty() || target[0] == '#' || std::regex_search(target, kScheme)) continue;
        target = target.substr(0, target.find('#'));
        const fs::path resolved =
            target[0] == '/' ? root / target.substr(1) : file.parent_path() / target;
        if (!fs::exists(resolved)) {
          found.push_back(fs::relative(file, root).string() + ":" + std::to_string(number) +
                          ": link " + (*it)[1].str() + " does not resolve");
        }
      }
    }
  }
  return found;
}

std::string lines_of(const std::vector<std::string>& items) {
  std::string text;
  for (const auto& i : items) text += i + "\n";
  return text;
}

TEST(RepositoryDocs, EveryMarkdownLinkResolves) {
  const auto broken = broken_links(redmill::testing::source_dir());
  EXPECT_TRUE(broken.empty()) << lines_of(broken);
}

TEST(RepositoryDocs, NothingRefersToDocumentsOutsideTheRepository) {
  const auto found = outside_references(redmill::testing::source_dir());
  EXPECT_TRUE(found.empty()) << lines_of(found);
}

TEST(RepositoryDocs, TheCheckersFindWhatTheyLookFor) {
  redmill::testing::TemporaryFolder folder;
  fs::create_directories(folder / "docs");
  std::ofstream(folder / "docs" / "good.md") << "[here](../README.md) [web](https://x.org/a.md) "
                                                "[top](#top) `[code](nowhere.md)`\n"
                                                "```\n[fenced](nowhere.md)\n```\n";
  std::ofstream(folder / "README.md") << "see [the doc](docs/good.md#part)\n";
  EXPECT_TRUE(broken_links(folder.path()).empty()) << lines_of(broken_links(folder.path()));
  EXPECT_TRUE(outside_references(folder.path()).empty());

  std::ofstream(folder / "docs" / "bad.md") << "text\n[gone](missing.md) and [dir](../nodir/)\n";
  std::ofstream(folder / "notes.cpp") << "// see " << outside_names()[1] << "\n";
  const auto broken = broken_links(folder.path());
  ASSERT_EQ(broken.size(), 2u) << lines_of(broken);
  EXPECT_EQ(broken[0], "docs/bad.md:2: link missing.md does not resolve");
  const auto outside = outside_references(folder.path());
  ASSERT_EQ(outside.size(), 1u) << lines_of(outside);
  EXPECT_EQ(outside[0], "notes.cpp:1: mentions " + outside_names()[1]);
}

}  // namespace
