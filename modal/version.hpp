#pragma once
#include <string_view>

namespace redmill {

// The library's version, "MAJOR.MINOR.PATCH".
std::string_view version();

}  // namespace redmill
