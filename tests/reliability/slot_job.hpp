#pragma once
// The job text of the reliability tests: a 3-tooth 6 mm slot in the reference material
// (Kt 1661.8, Kr 1240.8 N/mm^2) on two 250 Hz modes of 5e6 N/m and 4 % damping, in x and in y.
// Cases edit it by replacing its lines ("f_hz = 250.0", "stiffness_n_per_m = 5.0e6", ...).
#include <string>

namespace redmill::reliability {

// [tool], [material] and a [cut] of milling = "slot"; `cut`: the [cut] lines that follow it.
inline std::string slot_cut(const std::string& cut) {
  return "[tool]\nteeth = 3\ndiameter_mm = 6.0\n"
         "[material]\nkt_n_per_mm2 = 1661.8\nkr_n_per_mm2 = 1240.8\n"
         "[cut]\nmilling = \"slot\"\n" +
         cut;
}

// slot_cut(cut), then the two modes; `after` (sections such as [lobes] or [dri]) follows them.
inline std::string two_mode_job(const std::string& cut, const std::string& after = "") {
  return slot_cut(cut) +
         "[[modes.x]]\nf_hz = 250.0\nzeta = 0.04\nstiffness_n_per_m = 5.0e6\n"
         "[[modes.y]]\nf_hz = 250.0\nzeta = 0.04\nstiffness_n_per_m = 5.0e6\n" +
         after;
}

}  // namespace redmill::reliability
