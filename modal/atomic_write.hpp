#pragma once
// Every writer goes through here: the content goes to a temporary file in the target folder,
// is flushed and fsync'ed, then renamed over the target. An interrupted or failed write leaves the
// previous file untouched and no temporary file behind.
#include <filesystem>
#include <functional>
#include <string_view>

#include "modal/error.hpp"

namespace redmill {

struct AtomicWriteOptions {
  // Test hook: fail after the temporary file is complete but before the rename.
  bool inject_failure_before_rename = false;
};

// `write_to` fills the temporary file whose path it is given (it may open it by name, as HDF5
// does). On any failure the temporary file is removed and the target is left as it was.
Expected<void> write_atomically(
    const std::filesystem::path& target,
    const std::function<Expected<void>(const std::filesystem::path&)>& write_to,
    const AtomicWriteOptions& options = {});

Expected<void> write_text_atomically(const std::filesystem::path& target, std::string_view text,
                                     const AtomicWriteOptions& options = {});

}  // namespace redmill
