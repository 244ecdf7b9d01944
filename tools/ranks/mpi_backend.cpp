// The ranks over MPI (MPI_COMM_WORLD, duplicated). Only the thread that started MPI calls it
// (MPI_THREAD_FUNNELED): the planner exchanges after its worker threads have joined. Errors are
// returned, not fatal (MPI_ERRORS_RETURN), so that they reach the one-line error path.
#include <mpi.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "tools/ranks/internal_backend.hpp"

namespace redmill::cli::ranks::backend {
namespace {

// MPI counts are int: long messages go in pieces.
constexpr std::uint64_t kPieceBytes = std::uint64_t{1} << 30;
constexpr int kTag = 19;

Expected<void> checked(int code, const char* call) {
  if (code == MPI_SUCCESS) return {};
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(code, text, &length);
  return fail(std::string("MPI: ") + call + " failed: " + std::string(text, length));
}

class MpiGroup final : public planner::ProcessGroup {
 public:
  MpiGroup() {
    MPI_Comm_dup(MPI_COMM_WORLD, &comm_);
    MPI_Comm_set_errhandler(comm_, MPI_ERRORS_RETURN);
    MPI_Comm_rank(comm_, &rank_);
    MPI_Comm_size(comm_, &size_);
  }
  ~MpiGroup() override { MPI_Comm_free(&comm_); }
  int rank() const override { return rank_; }
  int size() const override { return size_; }

  Expected<std::vector<std::string>> gather_to_root(const std::string& local) override {
    const std::uint64_t length = local.size();
    std::vector<std::uint64_t> lengths(static_cast<std::size_t>(size_));
    if (auto ok =
            checked(MPI_Gather(&length, 1, MPI_UINT64_T, lengths.data(), 1, MPI_UINT64_T, 0, comm_),
                    "MPI_Gather");
        !ok) {
      return tl::unexpected(ok.error());
    }
    std::vector<std::string> parts;
    if (rank_ != 0) {
      for (std::uint64_t at = 0; at < length; at += kPieceBytes) {
        const int piece = static_cast<int>(std::min(kPieceBytes, length - at));
        if (auto ok =
                checked(MPI_Send(local.data() + at, piece, MPI_BYTE, 0, kTag, comm_), "MPI_Send");
            !ok) {
          return tl::unexpected(ok.error());
        }
      }
      return parts;
    }
    parts.resize(static_cast<std::size_t>(size_));
    parts[0] = local;
    for (int r = 1; r < size_; ++r) {
      std::string& part = parts[static_cast<std::size_t>(r)];
      part.resize(lengths[static_cast<std::size_t>(r)]);
      for (std::uint64_t at = 0; at < part.size(); at += kPieceBytes) {
        const int piece = static_cast<int>(std::min<std::uint64_t>(kPieceBytes, part.size() - at));
        if (auto ok = checked(
                MPI_Recv(part.data() + at, piece, MPI_BYTE, r, kTag, comm_, MPI_STATUS_IGNORE),
                "MPI_Recv");
            !ok) {
          return tl::unexpected(ok.error());
        }
      }
    }
    return parts;
  }

  Expected<void> broadcast_from_root(std::string& bytes) override {
    std::uint64_t length = bytes.size();
    if (auto ok = checked(MPI_Bcast(&length, 1, MPI_UINT64_T, 0, comm_), "MPI_Bcast"); !ok) {
      return ok;
    }
    bytes.resize(length);
    for (std::uint64_t at = 0; at < length; at += kPieceBytes) {
      const int piece = static_cast<int>(std::min(kPieceBytes, length - at));
      if (auto ok = checked(MPI_Bcast(bytes.data() + at, piece, MPI_BYTE, 0, comm_), "MPI_Bcast");
          !ok) {
        return ok;
      }
    }
    return {};
  }

 private:
  MPI_Comm comm_ = MPI_COMM_NULL;
  int rank_ = 0;
  int size_ = 1;
};

std::unique_ptr<MpiGroup>& group_storage() {
  static std::unique_ptr<MpiGroup> group;
  return group;
}

}  // namespace

bool built() { return true; }

std::string library_version() {
  char text[MPI_MAX_LIBRARY_VERSION_STRING];
  int length = 0;
  MPI_Get_library_version(text, &length);
  std::string version(text, static_cast<std::size_t>(length));
  version = version.substr(0, version.find('\n'));
  while (!version.empty() && (version.back() == ' ' || version.back() == '\0')) version.pop_back();
  return version;
}

planner::ProcessGroup* start(int& argc, char**& argv) {
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  group_storage() = std::make_unique<MpiGroup>();
  return group_storage().get();
}

void end() {
  int started = 0;
  int ended = 0;
  MPI_Initialized(&started);
  MPI_Finalized(&ended);
  if (!started || ended) return;
  group_storage().reset();
  MPI_Finalize();
}

}  // namespace redmill::cli::ranks::backend
