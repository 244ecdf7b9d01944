#pragma once
// Progress of a computation that reports none itself (one SDM solve, the forced response and walls
// of `dri`): while `work` runs, a second thread reports the elapsed time and the estimate through
// the progress callback (tools/terminal.hpp: a bar on a terminal, else a line every 5 s), e.g.
//   "redmill: stability: sdm solve, 320 steps per tooth period (dense): 10 s, about 11 s in all"
// Short runs print nothing: the first report comes after a second, and the line printer waits 5 s.
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>
#include <type_traits>
#include <utility>

#include "modal/progress.hpp"
#include "tools/work_limit.hpp"

namespace redmill::cli {

template <class Work>
auto with_heartbeat(const ProgressCallback& progress, const std::string& what, double estimated_s,
                    Work&& work) -> decltype(work()) {
  if (!progress) return work();
  std::mutex mutex;
  std::condition_variable wake;
  bool finished = false, reported = false;
  const auto start = std::chrono::steady_clock::now();
  const auto stage = [&](double elapsed_s) {
    return what + ": " + std::to_string(static_cast<long long>(elapsed_s)) + " s, " +
           (estimated_s > 0.0 ? about_duration(estimated_s) + " in all" : "running");
  };
  std::thread beat([&] {
    std::unique_lock<std::mutex> lock(mutex);
    while (!wake.wait_for(lock, std::chrono::seconds(1), [&] { return finished; })) {
      const double elapsed_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      reported = true;
      progress({stage(elapsed_s), 0, 0});
    }
  });
  const auto stop = [&] {
    {
      std::lock_guard<std::mutex> lock(mutex);
      finished = true;
    }
    wake.notify_one();
    beat.join();
  };
  try {
    if constexpr (std::is_void_v<decltype(work())>) {
      work();
      stop();
      if (reported) progress({what + ": done", 1, 1});
      return;
    } else {
      auto result = work();
      stop();
      if (reported) progress({what + ": done", 1, 1});
      return result;
    }
  } catch (...) {
    stop();
    throw;
  }
}

}  // namespace redmill::cli
