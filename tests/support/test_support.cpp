#include "tests/support/test_support.hpp"

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace redmill::testing {

TemporaryFolder::TemporaryFolder() {
  static std::atomic<int> counter{0};
  path_ = std::filesystem::path(REDMILL_BINARY_DIR) / "test-tmp" /
          ("t" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  std::filesystem::remove_all(path_);
  std::filesystem::create_directories(path_);
}

TemporaryFolder::~TemporaryFolder() {
  std::error_code ignored;
  std::filesystem::remove_all(path_, ignored);
}

std::filesystem::path datasets_dir() {
  return std::filesystem::path(REDMILL_SOURCE_DIR) / "datasets";
}
std::filesystem::path source_dir() { return REDMILL_SOURCE_DIR; }

unsigned test_seed(unsigned fallback) {
  const char* text = std::getenv("REDMILL_TEST_SEED");
  return text ? static_cast<unsigned>(std::strtoul(text, nullptr, 10)) : fallback;
}

int test_count(int fallback) {
  const char* text = std::getenv("REDMILL_TEST_COUNT");
  return text ? std::atoi(text) : fallback;
}

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

}  // namespace redmill::testing
