#pragma once
// Measured tool-tip FRFs for `redmill lobes` and `redmill dri` (--frf-x / --frf-y, and the cross
// FRFs --frf-xy / --frf-yx): FRF CSV or UFF 58 files, a stated mobility or accelerance converted
// to receptance, and a JSON note of which files and forms were used.
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

#include "stability/forced_response.hpp"

namespace redmill::cli {

struct ToolTipFrfs {
  stability::SampledToolTipFrf frf;  // receptances; an empty one is a rigid direction
  // {x: {file, form, form_stated, converted}, y, xy, yx: ...}, the given ones only
  nlohmann::json sources;
  bool empty() const { return frf.xx.f_hz.size() == 0 && frf.yy.f_hz.size() == 0; }
};

// The files of the flags, empty when not given. xy: x response to a y force; yx: y response to
// an x force (one of them alone stands for both, reciprocity).
struct ToolTipFrfPaths {
  std::string x;
  std::string y;
  std::string xy;
  std::string yx;
  bool any() const { return !x.empty() || !y.empty() || !xy.empty() || !yx.empty(); }
};

// Reads the files given (an empty path: that direction is rigid). A file that does not state
// its form is taken as receptance; a UFF FRF whose ordinate is not a displacement, velocity or
// acceleration over force is an error naming the file. A cross FRF needs both driving points,
// and then every file must have the frequency grid of the --frf-x file (error naming the file
// and `f_hz`).
ToolTipFrfs read_tool_tip_frfs(const ToolTipFrfPaths& paths);

}  // namespace redmill::cli
