// `redmill --version` says whether MPI support is built; a build without MPI started by an MPI
// launcher with several processes refuses in one line from rank 0, exit 2 on every rank
// (docs/mpi.md). The runs over ranks themselves are in mpi_cli_slow_test.cpp.
#include <gtest/gtest.h>

#include <string>

#include "tests/support/test_support.hpp"
#include "tests/tools/cli_support.hpp"

namespace redmill::testing {
namespace {

TEST(MpiCli, VersionSaysWhetherMpiIsBuilt) {
  TemporaryFolder tmp;
  const auto r = run_redmill(tmp.path(), {"--version"});
  ASSERT_EQ(r.exit_code, 0) << describe(r);
  const auto at = r.out.find("\nMPI: ");
  ASSERT_NE(at, std::string::npos) << r.out;
  const std::string mpi = r.out.substr(at + 6);
  if (REDMILL_MPI_BUILT) {
    EXPECT_EQ(mpi.find("not built"), std::string::npos) << r.out;
    EXPECT_NE(mpi.find_first_of("0123456789"), std::string::npos) << "no library version: " << mpi;
  } else {
    EXPECT_EQ(mpi, "not built\n");
  }
}

// What an OpenMPI launcher gives its processes, without the launcher.
TEST(MpiCli, ABuildWithoutMpiRefusesToRunAsSeveralRanks) {
  if (REDMILL_MPI_BUILT) {
    GTEST_SKIP() << "built with MPI (this is the REDMILL_MPI=OFF build's test; the sanitizer "
                    "tree of scripts/test.sh runs it)";
  }
  TemporaryFolder tmp;
  const std::vector<std::string> args{"kin", "--help"};
  const auto rank0 =
      run_redmill(tmp.path(), args, {.env = {"OMPI_COMM_WORLD_SIZE=2", "OMPI_COMM_WORLD_RANK=0"}});
  EXPECT_EQ(rank0.exit_code, 2) << describe(rank0);
  EXPECT_EQ(rank0.err.find('\n'), rank0.err.size() - 1) << "one line: " << rank0.err;
  EXPECT_NE(rank0.err.find("built without MPI support"), std::string::npos) << rank0.err;
  EXPECT_TRUE(rank0.out.empty()) << rank0.out;
  const auto rank1 =
      run_redmill(tmp.path(), args, {.env = {"OMPI_COMM_WORLD_SIZE=2", "OMPI_COMM_WORLD_RANK=1"}});
  EXPECT_EQ(rank1.exit_code, 2) << describe(rank1);
  EXPECT_TRUE(rank1.err.empty() && rank1.out.empty()) << describe(rank1);
  // One process under a launcher has nothing to share: it runs.
  const auto alone = run_redmill(tmp.path(), args, {.env = {"OMPI_COMM_WORLD_SIZE=1"}});
  EXPECT_EQ(alone.exit_code, 0) << describe(alone);
}

}  // namespace
}  // namespace redmill::testing
