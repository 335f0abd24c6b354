// The HDF5 layout of the results, snapshot and checkpoint files (docs/output.md is printed from
// it). Units are SI; "—" marks a dimensionless number.
#include "fibredem/io/output_layout.hpp"
#include <fmt/format.h>

namespace fibredem::layout {

namespace {

using Stages = std::vector<std::string>;
const Stages kAll = {};
const Stages kForming = {"generate", "deposit", "press", "emboss",
                         "bond",     "adhere",  "crepe"};  // write_structure
const Stages kPressing = {"press", "emboss"};
const Stages kZd = {"zd_compression"};
const Stages kTensile = {"tensile"};
const Stages kTests = {"zd_compression", "tensile"};

Item group(File f, std::string path, std::string meaning, Stages stages = kAll,
           std::string when = "") {
  return {f,
          Kind::Group,
          std::move(path),
          "",
          "",
          "",
          "",
          std::move(meaning),
          std::move(stages),
          std::move(when)};
}
Item data(File f, std::string path, std::string type, std::string shape, std::string unit,
          std::string meaning, Stages stages = kAll, std::string when = "") {
  return {f,
          Kind::Dataset,
          std::move(path),
          "",
          std::move(type),
          std::move(shape),
          std::move(unit),
          std::move(meaning),
          std::move(stages),
          std::move(when)};
}
Item attr(File f, std::string object, std::string name, std::string type, std::string unit,
          std::string meaning, Stages stages = kAll, std::string when = "") {
  return {f,        Kind::Attribute, std::move(object),  std::move(name),   std::move(type),
          "scalar", std::move(unit), std::move(meaning), std::move(stages), std::move(when)};
}

void results(std::vector<Item>& v) {
  const File R = File::Results;
  v.push_back(attr(R, "/", "fibrenet_output_format", "int32", "", "layout version (1)"));
  v.push_back(attr(R, "/", "hdf5_version", "string", "", "HDF5 library that wrote the file"));
  v.push_back(
      data(R, "/parameters", "string", "scalar", "", "the resolved case (TOML), as understood"));
  v.push_back(group(R, "/snapshots", "links to the snapshots"));
  v.push_back({R, Kind::Link, "/snapshots/<NNNNNN>", "", "", "", "",
               "snapshot NNNNNN (000000, 000001, … in write order): an external link to the root "
               "group of `<stage>.snapshots/NNNNNN.h5` (h5py, h5dump and ParaView follow it; keep "
               "the folder beside the file)",
               kAll, ""});

  v.push_back(group(R, "/timeseries",
                    "one row per `append_timeseries`; every series but a wall's of equal length"));
  const std::pair<const char*, const char*> energies[] = {
      {"kinetic", "translational kinetic energy"},
      {"rotational", "rotational kinetic energy"},
      {"bond_normal", "bond stretching energy"},
      {"bond_shear", "bond shear energy"},
      {"bond_bending", "bond bending energy"},
      {"bond_twist", "bond twist energy"},
      {"contact_normal", "contact normal energy"},
      {"contact_tangential", "contact tangential (spring) energy"},
      {"wall", "wall contact energy"},
      {"potential", "gravitational potential energy"},
      {"total", "the sum (`System::energies()`)"}};
  v.push_back(data(R, "/timeseries/time", "double", "T", "s", "simulated time"));
  for (const auto& [name, meaning] : energies)
    v.push_back(data(R, std::string("/timeseries/") + name, "double", "T", "J", meaning));
  v.push_back(data(R, "/timeseries/step", "int64", "T", "", "step"));
  v.push_back(data(R, "/timeseries/bonds", "int64", "T", "", "bonds present"));
  v.push_back(data(R, "/timeseries/broken", "int64", "T", "", "bonds broken so far"));
  v.push_back(data(R, "/timeseries/adhesives", "int64", "T", "", "adhesive bonds present"));
  const std::string walls = "the scene has walls";
  v.push_back(group(R, "/timeseries/walls", "one group per wall", kAll, walls));
  v.push_back(group(R, "/timeseries/walls/<wall>",
                    "the wall's name, or `wall<k>` (its index) when it has none", kAll, walls));
  const char* rows =
      "; a row per time-series row while the wall exists (a platen added or removed in the stage "
      "has fewer)";
  v.push_back(data(R, "/timeseries/walls/<wall>/force", "double", "rows × 3", "N",
                   std::string("force of the beads on the wall") + rows, kAll, walls));
  v.push_back(data(R, "/timeseries/walls/<wall>/position", "double", "rows × 3", "m",
                   std::string("the wall's point") + rows, kAll, walls));
  const std::string meshes = "the scene has mesh walls";
  v.push_back(group(R, "/timeseries/meshes", "one group per mesh wall", kAll, meshes));
  v.push_back(group(R, "/timeseries/meshes/<mesh>",
                    "the mesh's name, or `mesh<k>` (its index) when it has none", kAll, meshes));
  const std::string mesh_rows =
      "; a row per time-series row while the mesh exists (a blade added in the stage has fewer)";
  v.push_back(data(R, "/timeseries/meshes/<mesh>/force", "double", "rows × 3", "N",
                   "force of the beads on the mesh" + mesh_rows, kAll, meshes));
  v.push_back(data(R, "/timeseries/meshes/<mesh>/torque", "double", "rows × 3", "N m",
                   "torque of the beads on the mesh about its centre" + mesh_rows, kAll, meshes));
  v.push_back(data(R, "/timeseries/meshes/<mesh>/centre", "double", "rows × 3", "m",
                   "the mesh's centre" + mesh_rows, kAll, meshes));

  for (Item& i : broken_bond_items(R, "/broken_bonds")) v.push_back(std::move(i));
  for (Item& i : broken_bond_items(R, "/broken_adhesives", true)) v.push_back(std::move(i));

  // Each stage's /curve (OutputFile::write_curve, rewritten whole): 1-D columns of equal length.
  v.push_back(group(R, "/curve", "a stage's recorded table, one column per dataset",
                    {"deposit", "press", "emboss", "zd_compression", "tensile", "crepe"}));
  const auto column =
      [&](const char* name, const char* unit, const char* meaning, const Stages& s) {
    v.push_back(data(R, std::string("/curve/") + name, "double", "P", unit, meaning, s));
  };
  const auto figure = [&](const char* name, const char* unit, const char* meaning, const Stages& s,
                          const char* when = "") {
    v.push_back(attr(R, "/curve", name, "double", unit, meaning, s, when));
  };
  figure("pressure_drop", "Pa",
         "the fluid's drag on the beads per area along z, −ΣF_z / (L_x L_y), at the last step",
         {"deposit"});
  column("time", "s", "simulated time", {"press", "emboss", "zd_compression", "tensile"});
  const Stages kCrepe = {"crepe"};
  column("time", "s", "time since the stage's start", kCrepe);
  column("time_since_impact", "s", "time since the blade first felt the sheet (0 before)", kCrepe);
  column("blade_force_x", "N", "force of the beads on the blade along MD", kCrepe);
  column("blade_force_z", "N", "force of the beads on the blade along ZD", kCrepe);
  column("fibre_bonds_broken", "—", "share of the fibre–fibre bonds broken in the stage", kCrepe);
  column("adhesives_broken", "—", "share of the adhesive bonds broken in the stage", kCrepe);
  column("taken_off", "—", "beads drawn away past the take-off height", kCrepe);
  figure("machine_speed", "m/s", "Yankee surface speed", kCrepe);
  figure("reel_speed", "m/s", "take-off speed along the blade face", kCrepe);
  figure("pocket_angle", "rad", "blade face to Yankee surface", kCrepe);
  figure("impact_time", "s", "when the blade first felt the sheet (−1: never)", kCrepe);
  figure("crepe_frequency", "1/m",
         "peak of the periodogram of the sheet's height on the blade face", kCrepe);
  figure("crepe_amplitude", "m", "√2 × the standard deviation of that height profile", kCrepe);
  figure("profile_length", "m", "extent of the profile along the face", kCrepe);
  figure("caliper_before", "m", "the sheet's thickness at the start", kCrepe);
  figure("fibre_bonds_before", "—", "fibre–fibre bonds at the start", kCrepe);
  figure("adhesives_before", "—", "adhesive bonds at the start", kCrepe);
  figure("fibre_bonds_broken_at_0375ms", "—",
         "share of the fibre–fibre bonds broken 0.375 ms after the impact (−1: not reached)",
         kCrepe);
  figure("fragments", "—", "bonded clusters apart from the sheet", kCrepe);
  figure("dust_mass", "kg", "mass of the fragments at most 0.4 mm across", kCrepe);
  figure("lint_mass", "kg", "mass of the longer fragments", kCrepe);
  figure("fragment_speed", "m/s", "mass-weighted speed of the fragments", kCrepe);
  column("gap", "m", "platen gap above the floor, at the pattern's tips", kPressing);
  column("stress", "Pa", "platen force / area", kPressing);
  figure("pressed_thickness", "m", "gap when the platen stopped", kPressing);
  figure("pressure_at_hold", "Pa", "pressure at the end of the hold", kPressing);
  figure("thickness_after", "m", "thickness from the height profile at the stage's end", kPressing);
  figure("set_energy", "J", "strain energy released by setting the bond shapes (`set_shape`)",
         kPressing);
  figure("spring_back", "—", "(thickness after − pressed) / pressed; 0 without release", kPressing);

  column("strain", "—", "engineering strain 1 − h/h_0 (ZD); grip stretch / gauge length (tension)",
         kTests);
  column("thickness", "m", "platen gap h", kZd);
  column("density", "kg/m³", "basis weight / h", kZd);
  column("stress", "Pa", "top platen force / area", kZd);
  column("floor_stress", "Pa", "floor force / area", kZd);
  column("stress", "Pa", "right grip force / (width × thickness)", kTensile);
  column("broken_bonds", "—", "fibre–fibre bonds broken in the test so far", kTensile);
  column("broken_fibre_bonds", "—", "bonds within fibres broken in the test so far", kTensile);
  for (const char* mode : {"normal", "shear", "bending", "twist"})
    column(fmt::format("energy_{}", mode).c_str(), "J", "bond strain energy of the mode", kTests);
  column("energy_contact", "J", "contact energy (normal + tangential)", kTests);
  column("energy_wall", "J", "wall contact energy", kZd);
  column("kinetic", "J", "kinetic energy (translational + rotational)", kTests);
  column("kinetic_to_strain", "—", "kinetic / strain energy (0 without strain energy)", kZd);
  column("contacts_per_fibre", "—", "2 × fibre–fibre contacts / fibres", kZd);
  column("clusters", "—", "contact clusters", kZd);
  column("bridging_clusters", "—", "clusters touching both platens", kZd);
  column("bridging_energy_share", "—", "share of the contact energy in bridging clusters", kZd);
  figure("basis_weight", "kg/m²", "fibre mass per area", kTests);
  figure("area", "m²", "platen area", kZd);
  figure("initial_thickness", "m", "h_0: floor to the top of the network", kZd);
  figure("fibre_density", "kg/m³", "density of the fibre material", kZd);
  figure("transverse_modulus", "Pa", "transverse modulus of the fibre material", kZd);
  figure("strain_rate", "1/s", "engineering strain rate", kTests);
  figure("mass_scaling", "—", "factor on all masses during the test", kTests);
  figure("increment", "—", "strain of one quasistatic increment", kTests,
         "method = \"quasistatic\"");
  figure("tolerance", "—", "FIRE tolerance of an increment (relative to the load after the move)",
         kTests, "method = \"quasistatic\"");
  figure("thickness", "m", "sheet thickness from the height profile after the rest", kTensile);
  figure("density", "kg/m³", "basis weight / thickness", kTensile);
  figure("width", "m", "sheet width (y)", kTensile);
  figure("gauge_length", "m", "distance between the grip faces", kTensile);
  figure("bond_strength_scale", "—", "strength factor of the fibre–fibre bonds (thesis τ_b)",
         kTensile);
  // tensile_fit.hpp; also on a curve stopped by an error, for its points so far
  const char* measured = "the curve measures it (a peak after the first point, 3 points up to it)";
  figure("modulus", "Pa", "E: slope of the least-squares line σ_0 + E ε over the fit window",
         kTensile, measured);
  figure("intercept", "Pa", "σ_0: the line's stress at zero strain", kTensile, measured);
  figure("fit_strain", "—",
         "the fit window's end: the strain of its last point (the points up "
         "to a quarter of the strain at peak stress, at least 3)",
         kTensile, measured);
  figure("strength", "Pa", "σ_c: the peak stress", kTensile, measured);
  figure("strain_at_failure", "—", "ε_c: the strain at the peak stress", kTensile, measured);
  figure("elastic_strain_at_failure", "—", "(σ_c − σ_0) / E", kTensile, measured);
  figure("inelastic_strain_at_failure", "—", "ε_c − (σ_c − σ_0) / E", kTensile, measured);
  figure("stopped_by_error", "—",
         "1: the loading stopped on an error, the curve holds the points "
         "recorded up to it",
         kTests, "the loading failed");

  // OutputFile::write_structure; definitions in docs/forming.md.
  v.push_back(
      group(R, "/structure", "the network figures at the stage's end (docs/forming.md)", kForming));
  v.push_back(data(R, "/structure/orientation", "double", "4", "—",
                   "a_xx, a_xy, a_yx, a_yy: the in-plane orientation tensor of the fibre segments, "
                   "row-major 2×2 (a_yx = a_xy)",
                   kForming));
  const auto network = [&](const char* name, const char* unit, const char* meaning) {
    v.push_back(attr(R, "/structure", name, "double", unit, meaning, kForming));
  };
  network("fibres", "—", "chains of beads (a fibre broken in two counts as two)");
  network("beads", "—", "fibre beads");
  network("length_mean", "m", "mean contour length per fibre");
  network("length_sd", "m", "standard deviation of the contour length");
  network("shape_factor", "—", "mean end-to-end / contour length");
  network("basis_weight", "kg/m²", "fibre mass per area");
  network("thickness", "m", "thickness from the height profile");
  network("density", "kg/m³", "basis weight / thickness");
  network("relative_density", "—", "density / the fibre material's density");
  network("anisotropy", "—", "major / minor eigenvalue of the orientation tensor");
  network("principal_angle", "rad",
          "direction of the major eigenvector from x (MD), in (−π/2, π/2]");
  network("contacts_per_fibre", "—", "2 × overlapping bead pairs of different fibres / fibres");
  network("bonds_per_fibre", "—", "2 × fibre–fibre bonds / fibres");
}

void snapshot(std::vector<Item>& v) {
  const File S = File::Snapshot;
  v.push_back(attr(S, "/", "time", "double", "s", "simulated time"));
  v.push_back(attr(S, "/", "step", "int64", "", "step"));
  v.push_back(
      data(S, "/position", "double", "N × 3", "m", "bead centres (wrapped into the periodic box)"));
  v.push_back(data(S, "/velocity", "double", "N × 3", "m/s", "bead velocities"));
  v.push_back(data(S, "/angular_velocity", "double", "N × 3", "rad/s", "bead angular velocities"));
  v.push_back(data(S, "/orientation", "double", "N × 4", "—",
                   "unit quaternion w, x, y, z (body → world)", kAll,
                   "the beads have orientations (the scene has bonds)"));
  v.push_back(data(S, "/radius", "double", "N", "m", "bead radii"));
  v.push_back(data(S, "/fibre", "int32", "N", "", "fibre id (−1: a loose sphere)"));
  v.push_back(data(S, "/global_id", "int64", "N", "", "bead id, stable across sorting"));
  v.push_back(data(S, "/vertices", "int32", "N", "",
                   "0, 1, …, N − 1: the vertex cells of the XDMF file "
                   "(ParaView's Xdmf3 reader needs them)",
                   kAll, "the snapshot has no bonds"));
  v.push_back(group(S, "/bonds", "the bonds now"));
  v.push_back(data(S, "/bonds/pairs", "int32", "M × 2", "",
                   "the two beads of each bond, as row indices into this file's bead arrays"));
  v.push_back(data(S, "/bonds/gid", "int64", "M", "", "bond id"));
  v.push_back(data(S, "/bonds/type", "int32", "M", "", "bond type index"));
  v.push_back(group(S, "/contacts", "the bead pairs of the neighbour list that overlap now"));
  v.push_back(
      data(S, "/contacts/pairs", "int32", "C × 2", "", "the two beads (row indices, as bonds)"));
  v.push_back(data(S, "/contacts/overlap", "double", "C", "m", "δ = a_i + a_j − |x_i − x_j| > 0"));
}

std::vector<Item> build() {
  std::vector<Item> v;
  results(v);
  snapshot(v);
  for (Item& i : checkpoint_items()) v.push_back(std::move(i));
  return v;
}

std::vector<std::string> components(const std::string& path) {
  std::vector<std::string> parts;
  for (size_t at = 1; at <= path.size();) {
    const size_t end = std::min(path.find('/', at), path.size());
    if (end > at) parts.push_back(path.substr(at, end - at));
    at = end + 1;
  }
  return parts;
}

bool matches(const std::string& pattern, const std::string& path) {
  const auto p = components(pattern), o = components(path);
  if (p.size() != o.size()) return false;
  for (size_t k = 0; k < p.size(); ++k)
    if (p[k] != o[k] && p[k].front() != '<') return false;
  return true;
}

const char* file_name(File f) {
  switch (f) {
    case File::Results:
      return "results";
    case File::Snapshot:
      return "snapshot";
    case File::Checkpoint:
      return "checkpoint";
  }
  return "";
}
const char* kind_name(Kind k) {
  switch (k) {
    case Kind::Group:
      return "group";
    case Kind::Dataset:
      return "dataset";
    case Kind::Attribute:
      return "attribute";
    case Kind::Link:
      return "link";
  }
  return "";
}

std::string cell(std::string text) {  // a '|' would end a Markdown table cell
  for (size_t k = 0; (k = text.find('|', k)) != std::string::npos; k += 2) text.insert(k, "\\");
  return text;
}

std::string markdown_table(File file, bool with_stages) {
  std::string out =
      with_stages ? "| path | type | shape | unit | stages | meaning |\n|---|---|---|---|---|---|\n"
                  : "| path | type | shape | unit | meaning |\n|---|---|---|---|---|\n";
  for (const Item& i : items()) {
    if (i.file != file) continue;
    const std::string where = i.kind == Kind::Attribute
                                  ? fmt::format("`{}` attribute `{}`", i.path, i.attribute)
                                  : fmt::format("`{}`{}", i.path,
                                                i.kind == Kind::Group  ? " (group)"
                                                : i.kind == Kind::Link ? " (link)"
                                                                       : "");
    const std::string meaning = i.when.empty() ? i.meaning
                                : i.meaning.empty()
                                    ? "only when " + i.when
                                    : fmt::format("{}; only when {}", i.meaning, i.when);
    const std::string stages =
        i.stages.empty() ? "all" : fmt::format("{}", fmt::join(i.stages, ", "));
    out += fmt::format("| {} | {} | {} | {} |", where, i.type, i.shape, i.unit);
    if (with_stages) out += fmt::format(" {} |", stages);
    out += fmt::format(" {} |\n", cell(meaning));
  }
  return out;
}

}  // namespace

std::vector<Item> broken_bond_items(File file, const std::string& at, bool adhesive) {
  if (adhesive) {
    const std::string when = "the scene has had adhesive bonds";
    const auto column = [&](const char* name, const char* type, const char* shape, const char* unit,
                            const char* meaning) {
      return data(file, at + "/" + name, type, shape, unit, meaning, kAll, when);
    };
    return {group(file, at, "the broken adhesive bonds: one row per bond (extendible)", kAll, when),
            column("bond_gid", "int64", "A", "", "the adhesive bond's id"),
            column("gid_i", "int64", "A", "", "its bead's id"),
            column("gid_j", "int64", "A", "", "−1 − the index of its wall"),
            column("type", "int32", "A", "", "adhesive type index"),
            column("time", "double", "A", "s", "when it failed"),
            column("midpoint", "double", "A × 3", "m", "its place on the wall"),
            column("ratio", "double", "A × 4", "—",
                   "1 − B, B, 0, 0: the mode I and mode II shares at failure")};
  }
  return {group(file, at, "the broken-bond log: one row per bond broken (extendible)"),
          data(file, at + "/bond_gid", "int64", "B", "", "the bond's id"),
          data(file, at + "/gid_i", "int64", "B", "", "its first bead's id"),
          data(file, at + "/gid_j", "int64", "B", "", "its second bead's id"),
          data(file, at + "/type", "int32", "B", "", "bond type index"),
          data(file, at + "/time", "double", "B", "s", "when it broke"),
          data(file, at + "/midpoint", "double", "B × 3", "m", "bond midpoint at failure"),
          data(file, at + "/ratio", "double", "B × 4", "—",
               "f_r/F_r0, |f_s|/F_s0, |τ_b|/Γ_b0, |τ_t|/Γ_t0 at failure")};
}

const std::vector<Item>& items() {
  static const std::vector<Item> all = build();
  return all;
}

bool declared(File file, const std::string& object, const std::string& attribute) {
  for (const Item& i : items())
    if (i.file == file && i.attribute == attribute && matches(i.path, object)) return true;
  return false;
}

std::string reference(bool markdown) {
  if (!markdown) {
    std::string out;
    for (const Item& i : items())
      out += fmt::format("{}\t{}\t{}\t{}\t{}\t{}\t{}\t{}\t{}\n", file_name(i.file),
                         kind_name(i.kind), i.path, i.attribute.empty() ? "-" : i.attribute,
                         i.type.empty() ? "-" : i.type, i.shape.empty() ? "-" : i.shape,
                         i.unit.empty() ? "-" : i.unit,
                         i.stages.empty() ? "*" : fmt::format("{}", fmt::join(i.stages, ",")),
                         i.when.empty() ? "-" : i.when);
    return out;
  }
  return fmt::format(
      "Generated by `fibrenet layout --markdown` from `dem/src/io/output_layout.cpp` (the "
      "checkpoint's part from the field list of `dem/src/io/checkpoint.cpp`); do not edit by "
      "hand. The writers refuse an object the table does not declare. A shape letter is a "
      "length that varies between files, the same letter the same length within a file (N "
      "beads, M bonds, C contacts, B broken bonds, A broken adhesive bonds, T time-series rows, P "
      "points of a curve; "
      "`rows` is a length free for each array); \"stages\" are the stage types whose files hold "
      "the item.\n\n"
      "### The results file `<stage>.h5`\n\n{}\n"
      "### A snapshot file `<stage>.snapshots/NNNNNN.h5` (every stage)\n\n{}\n"
      "### A checkpoint `<stage>.checkpoint.h5`, `<stage>.partial.checkpoint.h5` (every stage)\n\n"
      "Scalars, strings and vectors are attributes of their group, arrays are datasets; booleans "
      "and enums are int32. `<k>` is the index of an item of a list (the group's attribute "
      "`count` says how many).\n\n{}",
      markdown_table(File::Results, true), markdown_table(File::Snapshot, false),
      markdown_table(File::Checkpoint, false));
}

}  // namespace fibredem::layout
