// The planner's work shared among the processes of a ProcessGroup (planner/process_group.hpp),
// without MPI: a group of threads standing for ranks. The root's plan and placement search are
// those of a single process, field for field (compared as their serialised bytes), for any
// number of ranks, more ranks than chunks included.
#include "planner/process_group.hpp"

#include <barrier>
#include <cmath>
#include <functional>
#include <thread>

#include <gtest/gtest.h>

#include "cellsim/paper_cell.hpp"
#include "modal/constants.hpp"
#include "planner/gamma_planner.hpp"
#include "planner/internal/plan_codec.hpp"
#include "planner/placement.hpp"
#include "stability/forced_response.hpp"
#include "tests/planner/paper_cut.hpp"

namespace redmill::planner {
namespace {

double rad(double deg) { return deg * kPi / 180.0; }

// Ranks as threads: each exchange is two barrier phases over shared slots.
class ThreadGroup {
 public:
  explicit ThreadGroup(int size) : size_(size), slots_(size), barrier_(size) {}

  class Member final : public ProcessGroup {
   public:
    Member(ThreadGroup& group, int rank) : group_(group), rank_(rank) {}
    int rank() const override { return rank_; }
    int size() const override { return group_.size_; }
    Expected<std::vector<std::string>> gather_to_root(const std::string& local) override {
      ++exchanges;
      group_.slots_[static_cast<std::size_t>(rank_)] = local;
      group_.barrier_.arrive_and_wait();
      std::vector<std::string> parts;
      if (rank_ == 0) parts = group_.slots_;
      group_.barrier_.arrive_and_wait();
      return parts;
    }
    Expected<void> broadcast_from_root(std::string& bytes) override {
      ++exchanges;
      if (rank_ == 0) group_.slots_[0] = bytes;
      group_.barrier_.arrive_and_wait();
      if (rank_ != 0) bytes = group_.slots_[0];
      group_.barrier_.arrive_and_wait();
      return {};
    }
    int exchanges = 0;

   private:
    ThreadGroup& group_;
    int rank_;
  };

  // Runs `work(member)` on every rank at once.
  void run(const std::function<void(Member&)>& work) {
    std::vector<Member> members;
    for (int r = 0; r < size_; ++r) members.emplace_back(*this, r);
    std::vector<std::thread> threads;
    for (int r = 0; r < size_; ++r) threads.emplace_back(work, std::ref(members[r]));
    for (auto& thread : threads) thread.join();
    exchanges.clear();
    for (const auto& member : members) exchanges.push_back(member.exchanges);
  }
  std::vector<int> exchanges;  // per rank, of the last run

 private:
  int size_;
  std::vector<std::string> slots_;
  std::barrier<> barrier_;
};

// Points of the paper cell with its true modes at every posture, and the peak-to-valley of the
// forced response as the objective.
struct Cell {
  cellsim::PaperCell cell = cellsim::paper_cell();
  PlannerInputs inputs;
  GammaSearchOptions options;

  explicit Cell(int points) {
    inputs.robot = &cell.robot;
    for (int i = 0; i < points; ++i) {
      ClPoint point;
      point.id = i + 1;
      point.position_m = cell.points[static_cast<std::size_t>(i % 15)].position_m;
      point.axis = Eigen::Vector3d::UnitZ();
      inputs.path.push_back(point);
    }
    inputs.job = testing::paper_cut();
    inputs.modes = [this](const robot::JointVector& q) -> Expected<stability::ToolTipModes> {
      const auto truth = cellsim::ground_truth_modes(cell, q);
      return stability::ToolTipModes{truth.x, truth.y};
    };
    inputs.response = [] {
      return [](const stability::MillingJob& job) -> Expected<ResponseMetrics> {
        auto steady = stability::forced_response(job);
        if (!steady) return tl::unexpected(steady.error());
        const auto y = steady->displacement_m.row(1);
        ResponseMetrics metrics;
        metrics.dri_um = (y.maxCoeff() - y.minCoeff()) * 1e6;
        metrics.dri = metrics.dri_um;
        return metrics;
      };
    };
    options.gamma_min_rad = rad(-30.0);
    options.gamma_max_rad = rad(30.0);
    options.gamma_step_rad = rad(15.0);
    options.threads = 1;
    options.chunk_points = 1;
  }
};

// The plan's bytes without the fields that say how the run went (seconds, threads, ranks).
std::string plan_bytes(GammaPlan plan) {
  plan.seconds = 0.0;
  plan.threads = 0;
  plan.ranks = 0;
  ByteWriter out;
  put(out, plan);
  return out.take();
}

std::string outcome_bytes(PlacementOutcome outcome) {
  outcome.seconds = 0.0;
  ByteWriter out;
  put(out, outcome);
  return out.take();
}

TEST(ProcessGroup, TheRootsPlanIsTheSingleProcessPlanForAnyNumberOfRanks) {
  Cell cell(5);
  const auto alone = plan_gamma(cell.inputs, cell.options);
  ASSERT_TRUE(alone && alone->success) << (alone ? alone->message : alone.error().message);
  const std::string expected = plan_bytes(*alone);
  // 5 chunks of one point: 2 and 3 ranks share them unevenly, 7 ranks leave two without work.
  for (const int size : {2, 3, 7}) {
    ThreadGroup group(size);
    std::vector<Expected<GammaPlan>> plans(static_cast<std::size_t>(size), fail("not run"));
    group.run([&](ThreadGroup::Member& member) {
      PlannerInputs inputs = cell.inputs;
      inputs.group = &member;
      plans[static_cast<std::size_t>(member.rank())] = plan_gamma(inputs, cell.options);
    });
    ASSERT_TRUE(plans[0]) << plans[0].error().message;
    EXPECT_FALSE(plans[0]->partial);
    EXPECT_EQ(plans[0]->ranks, size);
    EXPECT_EQ(plan_bytes(*plans[0]), expected) << size << " ranks";
    for (int r = 1; r < size; ++r) {
      ASSERT_TRUE(plans[static_cast<std::size_t>(r)]);
      EXPECT_TRUE(plans[static_cast<std::size_t>(r)]->partial) << "rank " << r;
    }
    EXPECT_EQ(group.exchanges, std::vector<int>(static_cast<std::size_t>(size), 1));
  }
}

TEST(ProcessGroup, TheRootsPlacementSearchIsTheSingleProcessSearch) {
  Cell cell(3);
  PlacementSearchOptions options;
  options.gamma = cell.options;
  options.dx_m = {-0.05, 0.0, 0.05};
  options.dy_m = {0.0, 0.4};  // the second row leaves the reach of some points
  const auto alone = search_placements(cell.inputs, options);
  ASSERT_TRUE(alone);
  for (const int size : {2, 4, 8}) {
    ThreadGroup group(size);
    std::vector<Expected<PlacementSearch>> searches(static_cast<std::size_t>(size),
                                                    fail("not run"));
    group.run([&](ThreadGroup::Member& member) {
      PlannerInputs inputs = cell.inputs;
      inputs.group = &member;
      searches[static_cast<std::size_t>(member.rank())] = search_placements(inputs, options);
    });
    ASSERT_TRUE(searches[0]) << searches[0].error().message;
    const PlacementSearch& root = *searches[0];
    EXPECT_FALSE(root.partial);
    EXPECT_EQ(root.ranks, size);
    EXPECT_EQ(root.ranking, alone->ranking) << size << " ranks";
    ASSERT_EQ(root.outcomes.size(), alone->outcomes.size());
    for (std::size_t i = 0; i < root.outcomes.size(); ++i) {
      EXPECT_EQ(outcome_bytes(root.outcomes[i]), outcome_bytes(alone->outcomes[i]))
          << "placement " << i << ", " << size << " ranks";
    }
    EXPECT_EQ(plan_bytes(root.best_plan), plan_bytes(alone->best_plan)) << size << " ranks";
    for (int r = 1; r < size; ++r) EXPECT_TRUE(searches[static_cast<std::size_t>(r)]->partial);
  }
}

// The root's progress decides for every rank: a search it stops after its first placement (the
// --allow-large estimate) stops everywhere, with no rank left waiting.
TEST(ProcessGroup, TheRootsCancellationStopsEveryRank) {
  Cell cell(2);
  PlacementSearchOptions options;
  options.gamma = cell.options;
  options.dx_m = {-0.05, 0.0, 0.05, 0.1};
  ThreadGroup group(2);
  std::vector<bool> cancelled(2, false);
  group.run([&](ThreadGroup::Member& member) {
    PlannerInputs inputs = cell.inputs;
    inputs.group = &member;
    const ProgressCallback stop_after_first = [](const Progress& p) { return p.done < 1; };
    auto search = search_placements(inputs, options, stop_after_first);
    ASSERT_TRUE(search) << search.error().message;
    cancelled[static_cast<std::size_t>(member.rank())] = search->cancelled;
  });
  EXPECT_TRUE(cancelled[0]);
  EXPECT_TRUE(cancelled[1]);
}

}  // namespace
}  // namespace redmill::planner
