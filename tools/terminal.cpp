#include "tools/terminal.hpp"

#include <unistd.h>

#include <chrono>
#include <iostream>
#include <memory>

#include "modal/atomic_write.hpp"
#include "tools/command_registry.hpp"

namespace redmill::cli {

std::vector<double> number_list(const std::string& text, const std::string& flag,
                                const NumberListFormat& format) {
  auto values = parse_number_list(text, flag, format);
  if (!values) throw CommandError(values.error().message);
  return std::move(*values);
}

ProgressCallback terminal_progress_bar(const std::string& label) {
  if (!::isatty(STDERR_FILENO)) {
    // Logs and pipes get a plain line every few seconds once a run lasts that long, so that a long
    // run is seen to be moving (and how far it is) also outside a terminal.
    struct LineState {
      std::chrono::steady_clock::time_point last = std::chrono::steady_clock::now();
    };
    auto state = std::make_shared<LineState>();
    return [label, state](const Progress& p) {
      const auto now = std::chrono::steady_clock::now();
      if (now - state->last < kProgressLineInterval) return true;
      state->last = now;
      if (p.total > 0) {
        std::fprintf(stderr, "redmill: %s: %zu/%zu (%.0f %%) %s\n", label.c_str(), p.done, p.total,
                     100.0 * static_cast<double>(p.done) / static_cast<double>(p.total),
                     p.stage.c_str());
      } else if (p.done > 0) {
        std::fprintf(stderr, "redmill: %s: %zu done %s\n", label.c_str(), p.done, p.stage.c_str());
      } else {
        std::fprintf(stderr, "redmill: %s: %s\n", label.c_str(), p.stage.c_str());
      }
      std::fflush(stderr);
      return true;
    };
  }
  struct State {
    std::chrono::steady_clock::time_point last{};
  };
  auto state = std::make_shared<State>();
  return [label, state](const Progress& p) {
    const auto now = std::chrono::steady_clock::now();
    const bool finished = p.total > 0 && p.done >= p.total;
    if (!finished && now - state->last < std::chrono::milliseconds(100)) return true;
    state->last = now;
    const int width = 30;
    const double fraction =
        p.total ? static_cast<double>(p.done) / static_cast<double>(p.total) : 0;
    const int filled = static_cast<int>(fraction * width);
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(width, '.');
    std::fprintf(stderr, "\r%s [%s] %zu/%zu %s\x1b[K", label.c_str(), bar.c_str(), p.done, p.total,
                 p.stage.c_str());
    if (finished) std::fprintf(stderr, "\n");
    return true;
  };
}

void write_output(const std::string& path, const std::string& text) {
  if (path.empty() || path == "-") {
    std::cout << text;
    if (!text.empty() && text.back() != '\n') std::cout << '\n';
    return;
  }
  if (auto written = write_text_atomically(path, text); !written) {
    throw CommandError(written.error().message);
  }
}

}  // namespace redmill::cli
