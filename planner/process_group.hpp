#pragma once
// The processes that share one run (the MPI ranks of `mpirun -np N redmill optimize|placement`)
// as the planner sees them, without MPI: which process this is and the two collective exchanges
// the planner needs. tools/ranks/ implements it over MPI; plan_gamma (the dynamics sweep's chunks)
// and search_placements (the placements) share their work through PlannerInputs::group.
//
// Every process of a group makes the same calls in the same order. The processes run the same
// program on machines of one type: bytes are exchanged as they are.
#include <string>
#include <vector>

#include "modal/error.hpp"

namespace redmill::planner {

class ProcessGroup {
 public:
  virtual ~ProcessGroup() = default;
  virtual int rank() const = 0;  // 0 = the root: it gathers the results and writes the outputs
  virtual int size() const = 0;
  // Every process passes its bytes; the root receives all of them in rank order, the others an
  // empty list.
  virtual Expected<std::vector<std::string>> gather_to_root(const std::string& local) = 0;
  // The root's `bytes` replace every other process's.
  virtual Expected<void> broadcast_from_root(std::string& bytes) = 0;

  bool root() const { return rank() == 0; }
};

// Chunk or placement `index` belongs to process `index % size` (round robin: neighbouring
// chunks, which cost about the same, go to different processes).
inline bool owned_by(int index, int rank, int size) { return size <= 1 || index % size == rank; }

}  // namespace redmill::planner
