#pragma once
// docs/interface.md as sections per command: each heading's section runs to the next heading of
// the same or a higher level; a heading belongs to the command it names (`redmill kin fk`).
// Shared by the tests that compare the doc with the registered commands and with real outputs.
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace redmill::testing {

struct Section {
  std::string path;  // the command path named by the heading ("redmill kin fk"), may be empty
  std::vector<std::string> lines;      // to the next heading of the same or a higher level
  std::vector<std::string> own_lines;  // to the next heading naming another command
};

// "redmill" followed by the longest run of command-like words: `redmill map gamma-plot` ->
// "redmill map gamma-plot"; "`redmill` (global options)" -> "redmill".
inline std::string command_path_of_heading(std::string heading) {
  for (char& c : heading) {
    if (c == '`' || c == '*') c = ' ';
  }
  std::istringstream words(heading);
  std::string word, path;
  bool in_path = false;
  static const std::regex kCommandWord("[a-z][a-z0-9-]*");
  while (words >> word) {
    if (!in_path) {
      if (word == "redmill") {
        in_path = true;
        path = "redmill";
      }
      continue;
    }
    if (!std::regex_match(word, kCommandWord)) break;
    path += " " + word;
  }
  return path;
}

// Each heading's section runs to the next heading of the same or a higher level, its own part to
// the next heading that names another command (fenced code blocks are not scanned for headings).
inline std::vector<Section> sections_of(const std::string& markdown) {
  struct Heading {
    std::size_t line;
    int level;
    std::string path;
  };
  std::vector<std::string> lines;
  std::istringstream in(markdown);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  std::vector<Heading> headings;
  bool fenced = false;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string& l = lines[i];
    if (l.rfind("```", 0) == 0) fenced = !fenced;
    if (fenced || l.empty() || l[0] != '#') continue;
    const std::size_t level = l.find_first_not_of('#');
    if (level == std::string::npos || l[level] != ' ') continue;
    headings.push_back({i, static_cast<int>(level), command_path_of_heading(l.substr(level))});
  }
  std::vector<Section> sections;
  for (std::size_t h = 0; h < headings.size(); ++h) {
    std::size_t end = lines.size();
    for (std::size_t k = h + 1; k < headings.size(); ++k) {
      if (headings[k].level <= headings[h].level) {
        end = headings[k].line;
        break;
      }
    }
    std::size_t own_end = end;
    for (std::size_t k = h + 1; k < headings.size() && headings[k].line < end; ++k) {
      if (!headings[k].path.empty() && headings[k].path != headings[h].path) {
        own_end = headings[k].line;
        break;
      }
    }
    Section s;
    s.path = headings[h].path;
    s.own_lines.assign(lines.begin() + static_cast<long>(headings[h].line),
                       lines.begin() + static_cast<long>(own_end));
    s.lines.assign(lines.begin() + static_cast<long>(headings[h].line),
                   lines.begin() + static_cast<long>(end));
    sections.push_back(std::move(s));
  }
  return sections;
}

inline std::string joined(const std::vector<std::string>& lines) {
  std::string text;
  for (const auto& l : lines) text += l + "\n";
  return text;
}

// The full section of `command` ("redmill map predict"); empty when the doc has none.
inline std::string section_text(const std::string& markdown, const std::string& command) {
  for (const auto& s : sections_of(markdown)) {
    if (s.path == command) return joined(s.lines);
  }
  return {};
}

}  // namespace redmill::testing
