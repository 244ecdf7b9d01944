#include "modal/atomic_write.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>

namespace redmill {
namespace {

namespace fs = std::filesystem;

fs::path temporary_path_for(const fs::path& target) {
  static std::atomic<unsigned> counter{0};
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::string name(1, '.');
  name.append(target.filename().string());
  name.append(".tmp.");
  name.append(std::to_string(::getpid()));
  name.push_back('.');
  name.append(std::to_string(counter++));
  return folder / name;
}

Expected<void> fsync_path(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) {
    return fail(path.string() + ": cannot open for fsync: " + std::strerror(errno));
  }
  const int rc = ::fsync(fd);
  const int saved = errno;
  ::close(fd);
  if (rc != 0) return fail(path.string() + ": fsync failed: " + std::strerror(saved));
  return {};
}

}  // namespace

Expected<void> write_atomically(const fs::path& target,
                                const std::function<Expected<void>(const fs::path&)>& write_to,
                                const AtomicWriteOptions& options) {
  if (target.empty()) return fail("output path is empty");
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    return fail(target.string() + ": folder '" + folder.string() + "' does not exist");
  }
  const fs::path temporary = temporary_path_for(target);
  auto cleanup = [&temporary] {
    std::error_code ignored;
    fs::remove(temporary, ignored);
  };
  if (auto written = write_to(temporary); !written) {
    cleanup();
    return tl::unexpected(with_context(target.string() + ": ", written.error()));
  }
  if (auto synced = fsync_path(temporary); !synced) {
    cleanup();
    return synced;
  }
  if (options.inject_failure_before_rename) {
    cleanup();
    return fail(target.string() + ": write interrupted before rename (injected failure)");
  }
  fs::rename(temporary, target, ec);
  if (ec) {
    cleanup();
    return fail(target.string() + ": cannot rename temporary file into place: " + ec.message());
  }
  if (auto synced = fsync_path(folder); !synced) return synced;
  return {};
}

Expected<void> write_text_atomically(const fs::path& target, std::string_view text,
                                     const AtomicWriteOptions& options) {
  return write_atomically(
      target,
      [text](const fs::path& temporary) -> Expected<void> {
        std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
        if (!out) return fail("cannot create temporary file " + temporary.string());
        out.write(text.data(), static_cast<std::streamsize>(text.size()));
        out.flush();
        if (!out) return fail("write to " + temporary.string() + " failed");
        return {};
      },
      options);
}

}  // namespace redmill
