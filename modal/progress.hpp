#pragma once
// Libraries never print: long jobs report through this callback, and the tool draws the bar.
#include <cstddef>
#include <functional>
#include <string>

namespace redmill {

struct Progress {
  std::string stage;      // what is being done, e.g. "posture 12 x"
  std::size_t done = 0;   // work items finished
  std::size_t total = 0;  // work items in all (0 when unknown)
};

// Returns false to ask the job to stop early (cancellation); the job then ends with a result that
// says it was cancelled.
using ProgressCallback = std::function<bool(const Progress&)>;

inline bool report(const ProgressCallback& callback, const Progress& progress) {
  return !callback || callback(progress);
}

}  // namespace redmill
