// TOML case file → System (the mapping of docs/case_files.md onto dem/include/fibredem/integrate/system.hpp).
#include "fibredem/case/case_file.hpp"
#include "fibredem/io/stl.hpp"
#include "fibredem/state/bead_spacing.hpp"
#include "case/bases.hpp"
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <sstream>

namespace fibredem {

namespace {

// A [[fibres]] or [[spheres]] entry and its beads, for messages about them.
struct CaseItem {
  std::string table;  // "fibres", "spheres"
  size_t index;       // in its table
  std::string where;  // of the key that placed the beads: "case.toml:12: key 'fibres.points'"
  toml::source_index line;
  size_t first, count;                // its beads
  std::string bead(size_t k) const {  // "bead 3 of fibres[1]"
    return fmt::format("{} {} of {}[{}]", table == "spheres" ? "sphere" : "bead", k - first, table,
                       index);
  }
};

// The entry of section `f` whose beads from `first` on were just added with `key`.
CaseItem case_item(const Section& f, const toml::table& entry, std::string table, size_t index,
                   std::string_view key, const System& s, size_t first) {
  return {std::move(table),
          index,
          f.where(key),
          entry.get(key)->source().begin.line,
          first,
          s.scene().beads.size() - first};
}

// A warning for the first bead of `item` outside the box in a direction it is not periodic in.
void warn_outside(const CaseItem& item, const System& s, std::vector<std::string>& warnings) {
  for (size_t k = item.first; k < item.first + item.count; ++k)
    for (int d = 0; d < 3; ++d) {
      const double x = s.scene().beads.x[k][d];
      if (s.scene().domain.periodic[d] ||
          (x >= s.scene().domain.lo[d] && x <= s.scene().domain.hi[d]))
        continue;
      warnings.push_back(fmt::format(
          "{}: {} is outside the box in {} ({} = {}, the box [{}, {}]); beads out of a box that is "
          "not periodic there move on freely: the box bounds only the contact search, which "
          "puts them in its edge cells",
          item.where, item.bead(k), "xyz"[d], "xyz"[d], format_quantity(x, dim::length),
          format_quantity(s.scene().domain.lo[d], dim::length),
          format_quantity(s.scene().domain.hi[d], dim::length)));
      return;
    }
}

// Beads of the case that a contact sees overlapping by more than Scene::kMaxOverlap: the first
// pair in the case's order is named, at the entry of its later bead.
void check_overlaps(const System& s, const std::vector<CaseItem>& items) {
  if (s.contact().normal == NormalLaw::None || s.scene().beads.size() < 2) return;
  NeighborList near;  // the contact search, with the pairs it excludes (chain neighbours)
  near.skin = 0;
  // Over the beads' extent in the non-periodic directions: beads outside the box would all
  // share its edge cells, and the search would compare each with every other.
  Domain extent = s.scene().domain;
  for (size_t i = 0; i < s.scene().beads.size(); ++i)
    for (int k = 0; k < 3; ++k)
      if (!extent.periodic[k]) {
        extent.lo[k] = std::min(extent.lo[k], s.scene().beads.x[i][k] - s.scene().beads.radius[i]);
        extent.hi[k] = std::max(extent.hi[k], s.scene().beads.x[i][k] + s.scene().beads.radius[i]);
      }
  near.build(s.scene().beads, extent, {s.contact().exclusion_bonds, &s.scene().book.bonded_pairs},
             false);
  std::pair<int, int> first{-1, -1};  // (later, earlier)
  size_t pairs = 0;
  for (size_t n = 0; n < near.size(); ++n) {
    if (s.scene().relative_overlap(near.i[n], near.j[n]) <= Scene::kMaxOverlap) continue;
    const std::pair<int, int> p{near.j[n], near.i[n]};  // i < j
    if (pairs++ == 0 || p < first) first = p;
  }
  if (pairs == 0) return;
  const auto item_of = [&](int bead) -> const CaseItem& {
    return *std::find_if(items.begin(), items.end(), [&](const CaseItem& c) {
      return static_cast<size_t>(bead) < c.first + c.count;
    });
  };
  const auto [j, i] = first;
  const CaseItem &b = item_of(j), &a = item_of(i);
  const int along = s.scene().beads.position_in_fibre[j] - s.scene().beads.position_in_fibre[i];
  throw Error(fmt::format(
      "{}: {} overlaps {} (line {}) by {:.3g} % of their contact radius 2 a_i a_j / (a_i + a_j); "
      "beads that touch may overlap by {:.3g} % at most{}{}",
      b.where, b.bead(j), a.bead(i), a.line, 100 * s.scene().relative_overlap(i, j),
      100 * Scene::kMaxOverlap,
      s.scene().beads.chain[i] == s.scene().beads.chain[j]
          ? fmt::format(" (these are {} bonds apart along one fibre, more than "
                        "contact.exclusion_bonds = {}: raise that or the bead spacing)",
                        along, s.contact().exclusion_bonds)
          : "",
      pairs > 1 ? fmt::format("; {} pairs overlap so", pairs) : ""));
}

void read_domain(Section& top, System& s, toml::table& out) {
  Section d(top.table("domain"), case_table("domain"), "domain");
  s.edit().domain.lo = d.vector("lo");
  s.edit().domain.hi = d.vector("hi");
  for (int k = 0; k < 3; ++k) {
    if (!(s.scene().domain.hi[k] > s.scene().domain.lo[k]))
      d.fail("hi", fmt::format("the domain is empty in {}: hi = {} is not above lo = {}", "xyz"[k],
                               format_quantity(s.scene().domain.hi[k], dim::length),
                               format_quantity(s.scene().domain.lo[k], dim::length)));
    if (!std::isfinite(s.scene().domain.hi[k] - s.scene().domain.lo[k]))
      d.fail("hi", fmt::format("the domain's size in {} overflows", "xyz"[k]));
  }
  for (const std::string& axis : d.names("periodic"))
    s.edit().domain.periodic[axis[0] - 'x'] = true;
  out.insert("domain", std::move(d.resolved));
}

// Returns the material names in the order of their ids.
std::vector<std::string> read_materials(Section& top, System& s, toml::table& out) {
  const toml::table& all = top.table("materials");
  if (all.empty()) top.fail("materials", "declare at least one [materials.NAME]");
  std::vector<std::string> names;
  toml::table resolved;
  for (const auto& [key, node] : all) {
    const std::string name(key.str());
    if (!node.is_table())
      top.fail("materials",
               fmt::format("'{}' is not a table [materials.{}]", excerpt(name), excerpt(name)));
    Section m(*node.as_table(), case_table("materials.NAME"), "materials." + name);
    Material mat;
    mat.name = name;
    mat.density = m.quantity("density");
    mat.youngs_modulus = m.quantity("youngs_modulus");
    mat.poisson_ratio = m.quantity("poisson_ratio");
    if (mat.poisson_ratio > 0.5) m.fail("poisson_ratio", "must be at most 0.5");
    mat.shear_modulus =
        m.quantity("shear_modulus", mat.youngs_modulus / (2 * (1 + mat.poisson_ratio)));
    mat.transverse_modulus = m.quantity("transverse_modulus", mat.youngs_modulus);
    mat.shear_coefficient = m.quantity("shear_coefficient");
    mat.restitution = m.quantity("restitution");
    mat.friction = m.quantity("friction");
    mat.bond_damping = m.quantity("bond_damping");
    mat.normal_strength = m.quantity("normal_strength");
    mat.shear_strength = m.quantity("shear_strength");
    mat.bending_strength = m.quantity("bending_strength");
    mat.twist_strength = m.quantity("twist_strength");
    s.edit().add_material(mat);
    names.push_back(name);
    resolved.insert(name, std::move(m.resolved));
  }
  out.insert("materials", std::move(resolved));
  return names;
}

// Bead centres of a fibre: resampled from `points`, or given as `beads`.
std::vector<Vec3> fibre_centres(Section& f, double a) {
  if (f.has("points") == f.has("beads"))
    f.fail(f.has("points") ? "beads" : "points",
           "give either points (a polyline) or beads (the bead centres), not both");
  if (f.has("points")) {
    const double spacing = f.quantity("bead_spacing", 2 * a);
    if (!within_bead_spacing(spacing, a))
      f.fail("bead_spacing", fmt::format("{} is more than 2 radius = {}: the beads would not touch",
                                         format_quantity(spacing, dim::length),
                                         format_quantity(2 * a, dim::length)));
    const std::vector<Vec3> polyline = f.points("points");
    try {
      return resample_polyline(polyline, spacing);
    } catch (const Error& e) {
      f.fail("points", e.what());
    }
  }
  if (f.has("bead_spacing")) f.fail("bead_spacing", "applies to points, not to explicit beads");
  const std::vector<Vec3> beads = f.points("beads");
  for (size_t k = 0; k + 1 < beads.size(); ++k) {
    const double d = (beads[k + 1] - beads[k]).norm();
    if (!within_bead_spacing(d, a))
      f.fail("beads",
             fmt::format("beads {} and {} are {} apart; the spacing must be in (0, 2 radius "
                         "= {}]",
                         k, k + 1, format_quantity(d, dim::length),
                         format_quantity(2 * a, dim::length)));
  }
  if (beads.empty()) f.fail("beads", "a fibre needs at least one bead");
  return beads;
}

// Before `more` beads join the scene from section `f`: the case file's total within kMaxCaseBeads.
void check_bead_count(const Section& f, const System& s, size_t more) {
  if (static_cast<double>(s.scene().beads.size() + more) > kMaxCaseBeads)
    f.fail("radius",
           fmt::format("{} more beads would make {}, more than the {:.0e} a case file may "
                       "list (generate larger scenes)",
                       more, s.scene().beads.size() + more, kMaxCaseBeads));
}

// After beads from `first` on joined with section `f`'s radius: their mass and inertia (ρπa²ℓ
// or 4/3ρπa³, and ⅖ma²) finite and positive, which absurd radii overflow or underflow.
void check_bead_masses(const Section& f, const System& s, size_t first) {
  for (size_t k = first; k < s.scene().beads.size(); ++k) {
    const double m = s.scene().beads.mass[k], I = s.scene().beads.inertia[k];
    if (!(m > 0 && I > 0 && std::isfinite(m) && std::isfinite(I)))
      f.fail("radius",
             fmt::format("a radius of {} gives beads of mass {:.3g} kg and inertia {:.3g} "
                         "kg m^2, outside the range of a double",
                         format_quantity(s.scene().beads.radius[k], dim::length), m, I));
  }
}

void read_fibres(Section& top, System& s, const std::vector<std::string>& materials,
                 std::vector<CaseItem>& items, toml::table& out) {
  toml::array resolved;
  for (const toml::node& entry : top.tables("fibres")) {
    Section f(*entry.as_table(), case_table("fibres"), "fibres");
    const int material = static_cast<int>(f.position("material", materials));
    const double a = f.quantity("radius");
    const std::vector<Vec3> centres = fibre_centres(f, a);
    const Vec3 velocity = f.vector("velocity");
    const std::vector<int64_t> fixed = f.indices("fixed_beads");
    const int first = static_cast<int>(s.scene().beads.size()),
              n = static_cast<int>(centres.size());
    check_bead_count(f, s, centres.size());
    s.edit().add_fibre(centres, a, material, f.boolean("mass_correction"));
    check_bead_masses(f, s, first);
    for (int k = first; k < first + n; ++k) s.edit().beads.v[k] = velocity;
    for (int64_t i : fixed) {
      if (i < -n || i >= n)
        f.fail("fixed_beads", fmt::format("bead {} does not exist: the fibre has {} beads", i, n));
      s.edit().beads.make_kinematic(first + static_cast<int>(i < 0 ? n + i : i));
    }
    items.push_back(case_item(f, *entry.as_table(), "fibres", resolved.size(),
                              f.has("points") ? "points" : "beads", s, first));
    resolved.push_back(std::move(f.resolved));
  }
  out.insert("fibres", std::move(resolved));
}

void read_spheres(Section& top, System& s, const std::vector<std::string>& materials,
                  std::vector<CaseItem>& items, toml::table& out) {
  toml::array resolved;
  for (const toml::node& entry : top.tables("spheres")) {
    Section g(*entry.as_table(), case_table("spheres"), "spheres");
    const int material = static_cast<int>(g.position("material", materials));
    const double a = g.quantity("radius");
    const Vec3 velocity = g.vector("velocity");
    const size_t first = s.scene().beads.size();
    const std::vector<Vec3> positions = g.points("positions");
    check_bead_count(g, s, positions.size());
    for (const Vec3& x : positions) {
      s.edit().add_fibre({x}, a, material);
      s.edit().beads.v.back() = velocity;
    }
    check_bead_masses(g, s, first);
    items.push_back(
        case_item(g, *entry.as_table(), "spheres", resolved.size(), "positions", s, first));
    resolved.push_back(std::move(g.resolved));
  }
  out.insert("spheres", std::move(resolved));
}

void read_walls(Section& top, System& s, const std::vector<std::string>& materials,
                toml::table& out) {
  toml::array resolved;
  for (const toml::node& entry : top.tables("walls")) {
    Section w(*entry.as_table(), case_table("walls"), "walls");
    PlaneWall wall;
    wall.name = w.text("name", fmt::format("wall{}", s.scene().walls.size()));
    wall.point = w.vector("point");
    wall.normal = w.vector("normal");
    if (wall.normal.norm() == 0) w.fail("normal", "the normal is zero");
    wall.velocity = w.vector("velocity");
    wall.material = static_cast<int>(w.position("material", materials));
    s.edit().walls.push_back(wall);
    resolved.push_back(std::move(w.resolved));
  }
  out.insert("walls", std::move(resolved));
}

// The STL file's path is relative to the case file that holds the key (Section::file); its
// vertices are scaled by `unit`, moved by `offset` and stored relative to the centre (by default
// their mean).
void read_meshes(Section& top, System& s, const std::vector<std::string>& materials,
                 toml::table& out) {
  toml::array resolved;
  for (const toml::node& entry : top.tables("meshes")) {
    Section w(*entry.as_table(), case_table("meshes"), "meshes");
    MeshWall mesh;
    mesh.name = w.text("name", fmt::format("mesh{}", s.scene().meshes.size()));
    const std::string file = w.file("file");
    TriangleMesh stl;
    try {
      stl = read_stl(file, w.quantity("unit"));
    } catch (const Error& e) {
      w.fail("file", e.what());
    }
    const Vec3 offset = w.vector("offset");
    Vec3 mean = Vec3::Zero();
    for (Vec3& v : stl.vertices) mean += (v += offset) / static_cast<double>(stl.vertices.size());
    mesh.centre = w.has("centre") ? w.vector("centre") : mean;
    if (!w.has("centre")) w.resolved.insert("centre", toml::array{mean.x(), mean.y(), mean.z()});
    for (Vec3& v : stl.vertices) v -= mesh.centre;
    mesh.vertices = std::move(stl.vertices);
    mesh.faces = std::move(stl.faces);
    mesh.velocity = w.vector("velocity");
    mesh.angular_velocity = w.vector("angular_velocity");
    mesh.material = static_cast<int>(w.position("material", materials));
    s.edit().meshes.push_back(std::move(mesh));
    resolved.push_back(std::move(w.resolved));
  }
  out.insert("meshes", std::move(resolved));
}

void read_contact(Section& top, System& s, toml::table& out) {
  Section c(top.table("contact"), case_table("contact"), "contact");
  s.edit_contact().normal = c.choice("model", normal_laws()).value;
  s.edit_contact().friction = c.boolean("friction");
  s.edit_contact().tangential = c.choice("tangential", tangential_laws()).value;
  s.edit_contact().exclusion_bonds = c.small_integer("exclusion_bonds");
  s.edit_contact().skin = c.quantity_or_auto("skin").value_or(-1);
  out.insert("contact", std::move(c.resolved));
}

void read_integration(Section& top, System& s, toml::table& out) {
  Section i(top.table("integration"), case_table("integration"), "integration");
  IntegrationSettings& in = s.edit_integration();
  in.scheme = i.choice("scheme", schemes()).value;
  const std::optional<double> dt = i.quantity_or_auto("dt");
  in.dt = dt.value_or(0);
  in.auto_dt = !dt;
  in.safety = i.quantity("safety");
  in.global_damping = i.quantity("global_damping");
  in.local_damping = i.quantity("local_damping");
  in.check_every = i.small_integer("check_every");
  in.max_step_fraction = i.quantity("max_step_fraction");
  in.sort_every = i.small_integer("sort_every");
  in.threads = i.small_integer("threads");
  in.bond_substeps = i.small_integer("bond_substeps");
  out.insert("integration", std::move(i.resolved));
}

Decomposition read_parallel(Section& top, toml::table& out) {
  Section p(top.table("parallel"), case_table("parallel"), "parallel");
  Decomposition d;
  d.balance = p.choice("balance", balances()).value;
  d.imbalance = p.quantity("imbalance");
  if (d.imbalance < 1) p.fail("imbalance", "the largest part is at least the mean: give ≥ 1");
  d.weights = p.choice("weights", weightings()).value;
  if (d.balance != Decomposition::Balance::Rcb && d.weights != Decomposition::Weights::Beads)
    p.fail("weights", "is for balance = \"rcb\" (the brick grid cuts the box evenly)");
  d.bricks_x = p.small_integer("bricks_x");
  d.bricks_y = p.small_integer("bricks_y");
  for (const auto& [key, n] :
       {std::pair{"bricks_x", d.bricks_x}, std::pair{"bricks_y", d.bricks_y}})
    if (d.balance != Decomposition::Balance::Bricks && n > 0)
      p.fail(key, "is for balance = \"bricks\" (RCB makes its own cuts)");
  out.insert("parallel", std::move(p.resolved));
  return d;
}

OutputSchedule read_output(Section& top, toml::table& out) {
  Section o(top.table("output"), case_table("output"), "output");
  OutputSchedule sched;
  sched.snapshot_every = o.quantity("snapshot_every");
  sched.timeseries_every = o.quantity_or_auto("timeseries_every");
  sched.checkpoint_every = o.quantity("checkpoint_every");
  out.insert("output", std::move(o.resolved));
  return sched;
}

}  // namespace

Case parse_case(std::string_view text, const std::string& file_name) {
  Case c;
  c.file = file_name;
  c.document = compose_case(text, file_name);
  Section top(c.document, case_table(""), "");
  System& s = c.system;
  toml::table& out = c.resolved;
  s.edit().gravity = top.vector("gravity");
  out = std::move(top.resolved);
  read_domain(top, s, out);
  const std::vector<std::string> materials = read_materials(top, s, out);
  std::vector<CaseItem> items;
  read_fibres(top, s, materials, items, out);
  read_spheres(top, s, materials, items, out);
  for (const CaseItem& item : items) warn_outside(item, s, c.warnings);
  read_walls(top, s, materials, out);
  read_meshes(top, s, materials, out);
  read_contact(top, s, out);
  check_overlaps(s, items);
  read_integration(top, s, out);
  c.decomposition = read_parallel(top, out);
  c.output = read_output(top, out);
  std::vector<std::string> provided;
  if (s.scene().beads.size() > 0) provided.push_back("beads");
  if (s.scene().bonds.size() > 0) provided.push_back("fibres");
  toml::array stages;
  c.stages = plan_stages(top.tables("stages"), provided, stages);
  if (s.scene().beads.size() == 0 &&
      (c.stages.empty() || c.stages.front().type->name != "generate"))
    throw Error(
        fmt::format("{}: the scene has no beads: add [[fibres]] or [[spheres]], or start "
                    "the stages with a generate stage",
                    file_name));
  out.insert("stages", std::move(stages));
  check_stages(c, s);
  return c;
}

Case read_case(const std::string& path) {
  if (std::filesystem::is_directory(path))
    throw Error(fmt::format("{}: is a directory, not a case file (TOML)", path));
  std::ifstream in(path);
  if (!in) throw Error(fmt::format("{}: cannot read the case file", path));
  std::ostringstream text;
  text << in.rdbuf();
  Case c = parse_case(text.str(), path);
  for (const std::string& w : c.warnings) fmt::print(stderr, "fibrenet: warning: {}\n", w);
  return c;
}

std::string Case::resolved_toml() const { return to_toml(resolved); }

void Case::set_up() {
  try {
    if (!stages.empty()) stages.front().stage->build(system);
    system.set_up();
  } catch (const Error& e) {
    throw Error(fmt::format("{}: setting up the scene: {}", file, e.what()));
  }
  check_schedule(*this, system.dt());
}

namespace {

// A table of the case as written (an empty one where there is none), read for its lines only.
const toml::table& written_table(const toml::node* n) {
  static const toml::table none;
  return n && n->is_table() ? *n->as_table() : none;
}

Section stage_section(const Case& c, size_t k) {
  const toml::array* all = c.document["stages"].as_array();
  return Section(written_table(all ? all->get(k) : nullptr), case_table("stages"), "stages", false);
}

}  // namespace

void check_stages(const Case& c, const System& scene, size_t first) {
  System layout;  // what the stages find of the scene: its box, walls and materials
  layout.edit().domain = scene.scene().domain;
  layout.edit().walls = scene.scene().walls;
  for (PlaneWall& w : layout.edit().walls)
    w.normal.normalize();  // as set-up does (parsing refused 0)
  layout.edit().materials = scene.scene().materials;
  for (size_t k = first; k < c.stages.size(); ++k) {
    const PlannedStage& st = c.stages[k];
    try {
      st.stage->check(layout);
    } catch (const Error& e) {
      stage_section(c, k).fail("type", fmt::format("stage \"{}\": {}", st.name, e.what()));
    }
    st.stage->leave(layout);
  }
}

void check_schedule(const Case& c, double dt) {
  const Section output(written_table(c.document.get("output")), case_table("output"), "output",
                       false);
  // Refused below dt: the schedule would come due many times in each step.
  const auto interval = [&](const char* key, double every, const char* otherwise) {
    if (every > 0 && every < dt)
      output.fail(key, fmt::format("{} is below the time step {}: give at least one step ({})",
                                   format_quantity(every, dim::time),
                                   format_quantity(dt, dim::time), otherwise));
  };
  interval("snapshot_every", c.output.snapshot_every, "or 0: at each stage's start and end");
  interval("timeseries_every", c.output.timeseries_every.value_or(0), "or \"auto\"");
  interval("checkpoint_every", c.output.checkpoint_every, "or 0: at each stage's end");
  for (size_t k = 0; k < c.stages.size(); ++k) {
    const PlannedStage& st = c.stages[k];
    const double step = st.dt_at(dt, c.system.integration().auto_dt);
    const double steps = st.steps ? static_cast<double>(*st.steps) : *st.duration / step;
    if (steps <= kMaxStageSteps) continue;
    const std::string at = st.steps ? ""
                                    : fmt::format("{} at its time step {} is ",
                                                  format_quantity(*st.duration, dim::time),
                                                  format_quantity(step, dim::time));
    stage_section(c, k).fail(st.steps ? "steps" : "duration",
                             fmt::format("{}{:.3g} steps, more than the {:.0e} a stage may take",
                                         at, steps, kMaxStageSteps));
  }
}

}  // namespace fibredem
