#pragma once
#include <filesystem>
#include <string>

namespace redmill::testing {

// A fresh folder under the build tree, removed when the object goes out of scope.
class TemporaryFolder {
 public:
  TemporaryFolder();
  ~TemporaryFolder();
  TemporaryFolder(const TemporaryFolder&) = delete;
  TemporaryFolder& operator=(const TemporaryFolder&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

// The repository's datasets/ folder (tests read data from the repository only).
std::filesystem::path datasets_dir();
std::filesystem::path source_dir();

// Seed for randomized tests: REDMILL_TEST_SEED if set, else `fallback`. Count likewise from
// REDMILL_TEST_COUNT, so CI can run small under sanitizers and large in Release.
unsigned test_seed(unsigned fallback);
int test_count(int fallback);

// The whole file as bytes ("" when it cannot be read), and `text` written as the whole file.
std::string slurp(const std::filesystem::path& path);
void write_file(const std::filesystem::path& path, const std::string& text);

}  // namespace redmill::testing
