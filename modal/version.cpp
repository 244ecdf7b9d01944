#include "modal/version.hpp"

namespace redmill {

std::string_view version() { return REDMILL_VERSION_STRING; }

}  // namespace redmill
