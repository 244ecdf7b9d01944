#include "stability/job_file.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "modal/constants.hpp"
#include "modal/modes_file.hpp"

namespace redmill::stability {
namespace {

using K = KeyBuilder;
constexpr KeyType kReal = KeyType::kReal;
constexpr KeyType kInt = KeyType::kInteger;
constexpr KeyType kBool = KeyType::kBoolean;
constexpr KeyType kText = KeyType::kString;
constexpr KeyType kList = KeyType::kRealList;
constexpr KeyType kTable = KeyType::kTable;
constexpr KeyType kTables = KeyType::kTableList;

TableSpec mode_table(const std::string& direction) {
  const bool oriented = direction == "oriented";
  TableSpec table{
      "modes." + direction,
      oriented
          ? std::string("one tool-tip mode along its own shape in the milling frame; several "
                        "[[modes.oriented]] entries add up")
          : "one tool-tip mode in " + direction + (direction == "x" ? " (feed)" : " (normal)") +
                "; several [[modes." + direction + "]] entries add up",
      {K("f_hz", kReal, "Hz").required().positive().doc("natural frequency"),
       K("zeta", kReal)
           .required()
           .above(0.0)
           .below(1.0)
           .slip(-1e300, 1.0, "a ratio, not a percentage: 4 % is 0.04")
           .doc("damping ratio"),
       K("stiffness_n_per_m", kReal, "N/m")
           .fallback("required unless modal_mass_kg")
           .positive()
           .slip(1e3, 1e13, "did you mean N/um? 5 N/um is 5e6 N/m")
           .doc("modal stiffness k = m w^2"),
       K("modal_mass_kg", kReal, "kg")
           .fallback("required unless stiffness_n_per_m")
           .positive()
           .doc("modal mass (instead of the stiffness)")}};
  if (oriented) {
    table.keys[2].doc = "modal stiffness along the shape (k / u_x^2 is the x driving point's)";
    table.keys.push_back(K("shape", kList)
                             .required()
                             .items(2, 3)
                             .doc("shape vector [x, y] or [x, y, z] in the milling frame (x "
                                  "feed, y normal, z tool axis); scaled to unit length"));
  }
  return table;
}

FileSchema make_schema() {
  const LobeOptions lo;
  const SdmOptions so;
  const DynamicResponseOptions dro;
  FileSchema schema;
  schema.name = "stability job";
  schema.tables = {
      {"",
       "the tables of a stability job",
       {K("tool", kTable).required().doc("the cutter"),
        K("material", kTable).required().doc("cutting-force coefficients"),
        K("cut", kTable).required().doc("the operation"),
        K("modes", kTable).doc("tool-tip modes: [[modes.x]] and [[modes.y]] (see each command)"),
        K("modes_file", KeyType::kPath)
            .fallback("none")
            .doc("MODES.json of `redmill fit` or `redmill map predict`, in place of [modes]"),
        K("lobes", kTable).doc("the sweep of `redmill lobes`"),
        K("sdm", kTable).doc("semi-discretization settings"),
        K("dri", kTable).doc("forced response, surface and dynamic response index"),
        K("runout", kTable).doc("tool runout")}},
      {"tool",
       "the cutter",
       {K("teeth", kInt).required().at_least(1).at_most(1000).doc("number of teeth"),
        K("diameter_mm", kReal, "mm")
            .required()
            .positive()
            .slip(0.02, 1e4, "did you give metres? 0.006 m is 6 mm")
            .doc("tool diameter"),
        K("helix_deg", kReal, "deg").fallback("0").above(-90.0).below(90.0).doc("helix angle"),
        K("axial_slices", kInt)
            .fallback("8 with a helix, else 1")
            .at_least(1)
            .at_most(10000)
            .doc("axial discretization of a helical tool")}},
      {"material",
       "linear cutting-force coefficients",
       {K("kt_n_per_mm2", kReal, "N/mm^2")
            .required()
            .positive()
            .slip(-1.0, 1e5, "that is N/m^2: 1.6e9 N/m^2 is 1600 N/mm^2")
            .doc("tangential coefficient"),
        K("kr_n_per_mm2", kReal, "N/mm^2")
            .required()
            .at_least(0.0)
            .slip(-1.0, 1e5, "that is N/m^2: 1.2e9 N/m^2 is 1200 N/mm^2")
            .doc("radial (normal) coefficient")}},
      {"cut",
       "the operation",
       {K("milling", kText).required().choices({"up", "down", "slot"}).doc("up, down or slot"),
        K("radial_depth_mm", kReal, "mm")
            .fallback("required unless radial_immersion or slot")
            .positive()
            .doc("radial depth a_e (<= tool.diameter_mm)"),
        K("radial_immersion", kReal)
            .fallback("1 for a slot")
            .above(0.0)
            .at_most(1.0)
            .doc("a_e / D (instead of radial_depth_mm)"),
        K("spindle_rpm", kReal, "rpm")
            .fallback("required (not by lobes)")
            .positive()
            .doc("spindle speed"),
        K("axial_depth_mm", kReal, "mm")
            .fallback("required (not by lobes)")
            .at_least(0.0)
            .doc("axial depth of cut a_p"),
        K("feed_per_tooth_mm", kReal, "mm").fallback("0").at_least(0.0).doc("feed per tooth f_z"),
        K("feed_mm_per_min", kReal, "mm/min")
            .fallback("0")
            .at_least(0.0)
            .doc("feed rate (instead of feed_per_tooth_mm): f_z = v_f / (teeth rpm)")}},
      {"modes",
       "the tool-tip modes per direction (a direction without modes is rigid)",
       {K("x", kTables).doc("[[modes.x]] entries: modes in the feed direction"),
        K("y", kTables).doc("[[modes.y]] entries: modes in the normal direction"),
        K("oriented", kTables)
            .doc("[[modes.oriented]] entries: modes with a shape vector (coupled x and y)")}},
      mode_table("x"),
      mode_table("y"),
      mode_table("oriented"),
      {"lobes",
       "the sweep of `redmill lobes` (and the optimizer's lobe plot)",
       {K("rpm_min", kReal, "rpm")
            .fallback(message_number(lo.rpm_min))
            .positive()
            .doc("lowest spindle speed"),
        K("rpm_max", kReal, "rpm")
            .fallback(message_number(lo.rpm_max))
            .positive()
            .doc("highest spindle speed (>= rpm_min)"),
        K("rpm_points", kInt)
            .fallback(std::to_string(lo.rpm_points))
            .at_least(1)
            .doc("spindle speeds, equally spaced"),
        K("depth_max_mm", kReal, "mm")
            .fallback(message_number(lo.depth_max_m * 1e3))
            .positive()
            .doc("depths are searched in (0, depth_max_mm]"),
        K("depth_scan_points", kInt)
            .fallback(std::to_string(lo.depth_scan_points))
            .at_least(1)
            .at_most(100000)
            .doc("coarse depth scan before the bracket is refined"),
        K("depth_tolerance", kReal)
            .fallback(message_number(lo.depth_tolerance))
            .above(1e-12)
            .below(0.5)
            .doc("relative width of the final depth bracket"),
        K("accuracy", kReal)
            .fallback(message_number(lo.accuracy))
            .above(0.0)
            .below(0.5)
            .doc("automatic steps: relative agreement of two refinement levels"),
        K("max_refinements", kInt)
            .fallback(std::to_string(lo.max_refinements))
            .at_least(0)
            .at_most(8)
            .doc("automatic steps: at most this many doublings"),
        K("search_density", kReal)
            .fallback(message_number(lo.search_density))
            .above(0.0)
            .at_most(1.0)
            .doc("automatic steps: first search level as a fraction of the [sdm] density"),
        K("threads", kInt)
            .fallback(std::to_string(lo.threads))
            .at_least(0)
            .at_most(4096)
            .doc("worker threads (0 = all cores)"),
        K("zero_order", kBool).fallback("true").doc("also compute the zero-order solution")}},
      {"sdm",
       "the semi-discretization (every command: the same cut gives the same result)",
       {K("order", kInt)
            .fallback("1")
            .at_least(0)
            .at_most(1)
            .doc("delay interpolation: 0 (the paper) or 1 (first order)"),
        K("steps", kInt)
            .fallback("automatic")
            .at_least(2)
            .at_most(100000)
            .doc("steps per tooth period (absent: automatic)"),
        K("steps_per_mode_period", kReal)
            .fallback(message_number(so.steps_per_mode_period))
            .at_least(1.0)
            .at_most(1e4)
            .doc("automatic steps: cutting steps per period of the highest mode"),
        K("min_cutting_steps", kInt)
            .fallback(std::to_string(so.min_cutting_steps))
            .at_least(1)
            .at_most(100000)
            .doc("automatic steps: at least this many cutting steps per tooth period"),
        K("solver", kText)
            .fallback("\"krylov\"")
            .choices({"krylov", "dense"})
            .doc("eigenvalue solver")}},
      {"dri",
       "the forced response, machined walls, roughness and dynamic response index",
       {K("definition", kText)
            .fallback("\"peak-to-valley\"")
            .choices({"peak-to-valley", "literal"})
            .doc("the index `dri` (and the optimizer's dri objective) reports"),
        K("revolutions", kInt)
            .fallback(std::to_string(dro.surface.revolutions))
            .at_least(1)
            .at_most(100000)
            .doc("spindle revolutions of feed in the wall profile"),
        K("points_per_feed", kInt)
            .fallback(std::to_string(dro.surface.points_per_feed))
            .at_least(4)
            .at_most(100000)
            .doc("profile grid points per feed per tooth"),
        K("samples_per_tooth_period", kInt)
            .fallback(std::to_string(dro.forced.samples_per_tooth_period))
            .at_least(8)
            .at_most(1 << 20)
            .doc("samples of the steady-state response per tooth period"),
        K("cutoff_mm", kReal, "mm")
            .fallback(message_number(dro.roughness.cutoff_m * 1e3))
            .positive()
            .doc("roughness cut-off wavelength lambda_c"),
        K("sections", kInt)
            .fallback(std::to_string(dro.roughness.sections))
            .at_least(1)
            .at_most(1000)
            .doc("sampling lengths for Rz")}},
      {"runout",
       "the tool's runout",
       {K("radius_offsets_um", kList, "um")
            .fallback("none")
            .items(0, 1000)
            .slip(-1e4, 1e4, "did you give mm? 0.005 mm is 5 um")
            .doc("per-tooth radius offsets, tooth 1 first"),
        K("eccentricity_um", kReal, "um")
            .fallback("0")
            .at_least(0.0)
            .slip(-1.0, 1e4, "did you give mm? 0.005 mm is 5 um")
            .doc("tool-axis offset from the spindle axis"),
        K("phase_deg", kReal, "deg").fallback("0").doc("angle of the offset from tooth 1")}},
  };
  return schema;
}

const TableSpec& spec(const char* name) {
  const TableSpec* table = job_schema().find(name);
  return *table;  // every name used below is declared in make_schema()
}

template <class T>
Expected<T> value_of(Expected<std::optional<T>> read, T fallback) {
  if (!read) return tl::unexpected(read.error());
  return read->value_or(fallback);
}

Expected<void> read_tool(const TomlTable& t, MillingJob& job) {
  if (auto ok = t.check_keys(); !ok) return ok;
  auto teeth = t.integer("teeth");
  if (!teeth) return tl::unexpected(teeth.error());
  job.tool.teeth = int(**teeth);
  auto diameter = t.real("diameter_mm");
  if (!diameter) return tl::unexpected(diameter.error());
  job.tool.diameter_m = **diameter * 1e-3;
  auto helix = value_of(t.real("helix_deg"), 0.0);
  if (!helix) return tl::unexpected(helix.error());
  job.tool.helix_rad = *helix * kRadPerDeg;
  auto slices =
      value_of<std::int64_t>(t.integer("axial_slices"), job.tool.helix_rad != 0.0 ? 8 : 1);
  if (!slices) return tl::unexpected(slices.error());
  job.axial_slices = int(*slices);
  return {};
}

Expected<void> read_material(const TomlTable& t, MillingJob& job) {
  if (auto ok = t.check_keys(); !ok) return ok;
  auto kt = t.real("kt_n_per_mm2");
  if (!kt) return tl::unexpected(kt.error());
  auto kr = t.real("kr_n_per_mm2");
  if (!kr) return tl::unexpected(kr.error());
  job.coefficients.kt_n_per_m2 = **kt * 1e6;
  job.coefficients.kr_n_per_m2 = **kr * 1e6;
  return {};
}

Expected<void> read_cut(const TomlTable& t, bool require_operating_point, MillingJob& job) {
  if (auto ok = t.check_keys(); !ok) return ok;
  auto milling = t.text("milling");
  if (!milling) return tl::unexpected(milling.error());
  job.cut.milling = **milling == "up"     ? MillingKind::kUp
                    : **milling == "down" ? MillingKind::kDown
                                          : MillingKind::kSlot;
  for (const auto& [a, b] : {std::pair{"radial_depth_mm", "radial_immersion"},
                             std::pair{"feed_per_tooth_mm", "feed_mm_per_min"}}) {
    if (t.has(a) && t.has(b)) {
      return fail(t.source() + ": " + t.key_name(a) + " and " + t.key_name(b) +
                  ": give one of them, not both");
    }
  }
  auto radial_depth = t.real("radial_depth_mm");
  if (!radial_depth) return tl::unexpected(radial_depth.error());
  auto immersion = t.real("radial_immersion");
  if (!immersion) return tl::unexpected(immersion.error());
  const double diameter_mm = job.tool.diameter_m * 1e3;
  if (*radial_depth) {
    if (!(**radial_depth <= diameter_mm * (1 + 1e-12))) {
      return fail(t.source() + ": cut.radial_depth_mm = " + message_number(**radial_depth) +
                  ": must lie in (0, tool.diameter_mm = " + message_number(diameter_mm) + "]");
    }
    job.cut.radial_immersion = std::min(1.0, **radial_depth / diameter_mm);
  } else if (*immersion) {
    job.cut.radial_immersion = **immersion;
  } else if (job.cut.milling == MillingKind::kSlot) {
    job.cut.radial_immersion = 1.0;
  } else {
    return tl::unexpected(t.error("radial_depth_mm", "missing (or give cut.radial_immersion)"));
  }
  auto rpm = t.real("spindle_rpm");
  if (!rpm) return tl::unexpected(rpm.error());
  auto depth = t.real("axial_depth_mm");
  if (!depth) return tl::unexpected(depth.error());
  if (require_operating_point) {
    if (!*rpm) return tl::unexpected(t.error("spindle_rpm", "missing (required)"));
    if (!*depth) return tl::unexpected(t.error("axial_depth_mm", "missing (required)"));
  }
  // A sweep ignores the operating point; keep a valid placeholder for validation.
  job.cut.spindle_rpm = rpm->value_or(1000.0);
  job.cut.axial_depth_m = depth->value_or(0.0) * 1e-3;
  auto fz = t.real("feed_per_tooth_mm");
  if (!fz) return tl::unexpected(fz.error());
  auto vf = t.real("feed_mm_per_min");
  if (!vf) return tl::unexpected(vf.error());
  if (*fz) {
    job.cut.feed_per_tooth_m = **fz * 1e-3;
  } else if (*vf) {
    // f_z = v_f / (N Omega).
    job.cut.feed_per_tooth_m = **vf * 1e-3 / (job.tool.teeth * job.cut.spindle_rpm);
    if (!(job.cut.feed_per_tooth_m <= 0.1)) {
      // Name the key the user wrote, not the derived feed per tooth.
      return fail(t.source() + ": cut.feed_mm_per_min = " + message_number(**vf) +
                  " is a feed per tooth of " + message_number(job.cut.feed_per_tooth_m * 1e3) +
                  " mm at " + message_number(job.cut.spindle_rpm) + " rpm and " +
                  std::to_string(job.tool.teeth) + " teeth: must be at most 100 mm");
    }
  } else {
    job.cut.feed_per_tooth_m = 0.0;
  }
  return {};
}

Expected<void> read_modes(const TomlTable& root, const JobReadOptions& options, MillingJob& job,
                          std::filesystem::path& modes_file) {
  auto table = root.table("modes", spec("modes"));
  if (!table) return tl::unexpected(table.error());
  if (table->present() && options.modes == ModesPolicy::kForbidden) {
    return tl::unexpected(root.error(
        "modes", "not allowed here" + (options.modes_forbidden_reason.empty()
                                           ? std::string()
                                           : " (" + options.modes_forbidden_reason + ")")));
  }
  if (auto ok = table->check_keys(); !ok) return ok;
  if (root.has("modes_file")) {
    if (options.modes == ModesPolicy::kForbidden) {
      return tl::unexpected(root.error(
          "modes_file", "not allowed here" + (options.modes_forbidden_reason.empty()
                                                  ? std::string()
                                                  : " (" + options.modes_forbidden_reason + ")")));
    }
    if (table->present()) {
      return tl::unexpected(root.error("modes_file", "and [modes]: give one of them, not both"));
    }
    auto path = root.path("modes_file");
    if (!path) return tl::unexpected(path.error());
    auto file = read_modes_file(**path);
    if (!file) {
      return tl::unexpected(root.error("modes_file", file.error().message));
    }
    job.modes.x = file->x;
    job.modes.y = file->y;
    modes_file = **path;
    return {};
  }
  for (const char* direction : {"x", "y", "oriented"}) {
    const std::string name = std::string("modes.") + direction;
    auto entries = table->tables(direction, spec(name.c_str()));
    if (!entries) return tl::unexpected(entries.error());
    const bool oriented = direction[0] == 'o';
    auto& modes = direction[0] == 'x' ? job.modes.x : job.modes.y;
    for (const auto& entry : *entries) {
      if (auto ok = entry.check_keys(); !ok) return ok;
      const bool k = entry.has("stiffness_n_per_m");
      const bool m = entry.has("modal_mass_kg");
      if (k == m) {
        return tl::unexpected(entry.error(
            "stiffness_n_per_m",
            k ? "and " + entry.key_name("modal_mass_kg") + ": give one of them, not both"
              : "missing (or give modal_mass_kg)"));
      }
      Mode mode;
      auto f = entry.real("f_hz");
      if (!f) return tl::unexpected(f.error());
      auto zeta = entry.real("zeta");
      if (!zeta) return tl::unexpected(zeta.error());
      auto stiffness = entry.real("stiffness_n_per_m");
      if (!stiffness) return tl::unexpected(stiffness.error());
      auto mass = entry.real("modal_mass_kg");
      if (!mass) return tl::unexpected(mass.error());
      mode.natural_frequency_hz = **f;
      mode.damping_ratio = **zeta;
      mode.stiffness_n_per_m = stiffness->value_or(0.0);
      mode.modal_mass_kg = mass->value_or(0.0);
      if (!oriented) {
        modes.push_back(mode);
        continue;
      }
      auto shape = entry.reals("shape");
      if (!shape) return tl::unexpected(shape.error());
      ShapedMode shaped;
      shaped.mode = mode;
      shaped.shape = Eigen::Vector3d::Zero();
      for (std::size_t i = 0; i < (*shape)->size(); ++i) shaped.shape[i] = (**shape)[i];
      // A shape along the tool axis alone cannot chatter in the cutting plane: the library
      // would leave it out; a mode the user wrote is refused instead of dropped unseen.
      if (shaped.shape.head<2>().norm() == 0.0) {
        return tl::unexpected(entry.error(
            "shape", "has no component in the cutting plane (x, y): the mode cannot chatter"));
      }
      job.modes.oriented.push_back(shaped);
    }
  }
  const bool none = job.modes.empty();
  if (table->present() && none) {
    return tl::unexpected(root.error(
        "modes",
        "no [[modes.x]], [[modes.y]] or [[modes.oriented]] entry (the tool would be rigid)"));
  }
  if (none && options.modes == ModesPolicy::kRequired) {
    return fail(root.source() +
                ": modes: missing (give [[modes.x]] and/or [[modes.y]] with f_hz, zeta and "
                "stiffness_n_per_m, or modes_file = \"MODES.json\")");
  }
  return {};
}

template <class Target, class Source>
Expected<void> assign(Expected<std::optional<Source>> read, Target& target) {
  if (!read) return tl::unexpected(read.error());
  if (*read) target = static_cast<Target>(**read);
  return {};
}

Expected<void> read_lobes(const TomlTable& t, LobeOptions& o) {
  if (auto ok = t.check_keys(); !ok) return ok;
  for (auto ok :
       {assign(t.real("rpm_min"), o.rpm_min), assign(t.real("rpm_max"), o.rpm_max),
        assign(t.integer("rpm_points"), o.rpm_points),
        assign(t.integer("depth_scan_points"), o.depth_scan_points),
        assign(t.real("depth_tolerance"), o.depth_tolerance),
        assign(t.real("accuracy"), o.accuracy),
        assign(t.integer("max_refinements"), o.max_refinements),
        assign(t.real("search_density"), o.search_density), assign(t.integer("threads"), o.threads),
        assign(t.boolean("zero_order"), o.zero_order)}) {
    if (!ok) return ok;
  }
  auto depth_max = t.real("depth_max_mm");
  if (!depth_max) return tl::unexpected(depth_max.error());
  if (*depth_max) o.depth_max_m = **depth_max * 1e-3;
  if (auto ok = check(o); !ok) return fail(t.source() + ": " + ok.error().message);
  return {};
}

Expected<void> read_sdm(const TomlTable& t, SdmOptions& o) {
  if (auto ok = t.check_keys(); !ok) return ok;
  auto order = t.integer("order");
  if (!order) return tl::unexpected(order.error());
  if (*order) o.order = **order == 0 ? SdmOrder::kZeroth : SdmOrder::kFirst;
  for (auto ok : {assign(t.integer("steps"), o.steps),
                  assign(t.real("steps_per_mode_period"), o.steps_per_mode_period),
                  assign(t.integer("min_cutting_steps"), o.min_cutting_steps)}) {
    if (!ok) return ok;
  }
  auto solver = t.text("solver");
  if (!solver) return tl::unexpected(solver.error());
  if (*solver)
    o.eigen_solver = **solver == "dense" ? SdmEigenSolver::kDense : SdmEigenSolver::kKrylov;
  if (auto ok = check(o); !ok) return fail(t.source() + ": " + ok.error().message);
  return {};
}

Expected<void> read_dri(const TomlTable& t, DynamicResponseOptions& o) {
  if (auto ok = t.check_keys(); !ok) return ok;
  auto definition = t.text("definition");
  if (!definition) return tl::unexpected(definition.error());
  if (*definition) {
    o.definition =
        **definition == "literal" ? DriDefinition::kLiteral : DriDefinition::kPeakToValley;
  }
  for (auto ok : {assign(t.integer("revolutions"), o.surface.revolutions),
                  assign(t.integer("points_per_feed"), o.surface.points_per_feed),
                  assign(t.integer("samples_per_tooth_period"), o.forced.samples_per_tooth_period),
                  assign(t.integer("sections"), o.roughness.sections)}) {
    if (!ok) return ok;
  }
  auto cutoff = t.real("cutoff_mm");
  if (!cutoff) return tl::unexpected(cutoff.error());
  if (*cutoff) o.roughness.cutoff_m = **cutoff * 1e-3;
  return {};
}

Expected<void> read_runout(const TomlTable& t, Runout& r) {
  if (auto ok = t.check_keys(); !ok) return ok;
  auto offsets = t.reals("radius_offsets_um");
  if (!offsets) return tl::unexpected(offsets.error());
  if (*offsets) {
    r.radius_offsets_m.clear();
    for (double v : **offsets) r.radius_offsets_m.push_back(v * 1e-6);
  }
  auto eccentricity = t.real("eccentricity_um");
  if (!eccentricity) return tl::unexpected(eccentricity.error());
  if (*eccentricity) r.eccentricity_m = **eccentricity * 1e-6;
  auto phase = t.real("phase_deg");
  if (!phase) return tl::unexpected(phase.error());
  if (*phase) r.phase_rad = **phase * kRadPerDeg;
  return {};
}

}  // namespace

const FileSchema& job_schema() {
  static const FileSchema schema = make_schema();
  return schema;
}

Expected<JobFile> parse_job_file(const TomlDocument& document, const JobReadOptions& options) {
  const TomlTable root = document.root(spec(""));
  if (auto ok = root.check_keys(options.extra_top_level); !ok) return tl::unexpected(ok.error());
  JobFile out;
  out.source = document.source();
  auto table = [&](const char* name) { return root.table(name, spec(name)); };
  auto tool = table("tool");
  if (!tool) return tl::unexpected(tool.error());
  if (auto ok = read_tool(*tool, out.job); !ok) return tl::unexpected(ok.error());
  auto material = table("material");
  if (!material) return tl::unexpected(material.error());
  if (auto ok = read_material(*material, out.job); !ok) return tl::unexpected(ok.error());
  auto cut = table("cut");
  if (!cut) return tl::unexpected(cut.error());
  if (auto ok = read_cut(*cut, options.require_operating_point, out.job); !ok) {
    return tl::unexpected(ok.error());
  }
  if (auto ok = read_modes(root, options, out.job, out.modes_file); !ok)
    return tl::unexpected(ok.error());
  auto checked = validated(out.job);
  if (!checked) return fail(out.source + ": " + checked.error().message);
  out.job = *checked;

  auto lobes = table("lobes");
  if (!lobes) return tl::unexpected(lobes.error());
  out.has_lobes = lobes->present();
  if (auto ok = read_lobes(*lobes, out.lobes); !ok) return tl::unexpected(ok.error());
  auto sdm = table("sdm");
  if (!sdm) return tl::unexpected(sdm.error());
  out.has_sdm = sdm->present();
  if (auto ok = read_sdm(*sdm, out.sdm); !ok) return tl::unexpected(ok.error());
  auto dri = table("dri");
  if (!dri) return tl::unexpected(dri.error());
  out.has_dri = dri->present();
  if (auto ok = read_dri(*dri, out.response); !ok) return tl::unexpected(ok.error());
  auto runout = table("runout");
  if (!runout) return tl::unexpected(runout.error());
  out.has_runout = runout->present();
  if (auto ok = read_runout(*runout, out.response.forced.runout); !ok) {
    return tl::unexpected(ok.error());
  }
  if (const auto& offsets = out.response.forced.runout.radius_offsets_m;
      !offsets.empty() && static_cast<int>(offsets.size()) != out.job.tool.teeth) {
    // One offset per tooth: a shorter list is not padded with zeros, a longer one not cut.
    return fail(out.source + ": runout.radius_offsets_um: " + std::to_string(offsets.size()) +
                " values for " + std::to_string(out.job.tool.teeth) +
                " teeth (one per tooth, tooth 1 first)");
  }
  if (auto ok = check(out.response); !ok) return fail(out.source + ": " + ok.error().message);
  return out;
}

Expected<JobFile> parse_job_file(std::string_view toml_text, const std::string& source,
                                 const JobReadOptions& options) {
  auto document = TomlDocument::parse(toml_text, source);
  if (!document) return tl::unexpected(document.error());
  return parse_job_file(*document, options);
}

Expected<JobFile> read_job_file(const std::filesystem::path& path, const JobReadOptions& options) {
  auto document = TomlDocument::read(path);
  if (!document) return tl::unexpected(document.error());
  return parse_job_file(*document, options);
}

}  // namespace redmill::stability
