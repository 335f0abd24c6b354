// TOML case file → System (the mapping of docs/case_files.md onto dem/include/fibredem/system.hpp).
#include "fibredem/case_file.hpp"
#include <cctype>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <sstream>

namespace fibredem {

namespace {

void read_domain(Section& top, System& s, toml::table& out) {
  Section d(top.table("domain"), case_table("domain"), "domain");
  s.domain.lo = d.vector("lo");
  s.domain.hi = d.vector("hi");
  for (int k = 0; k < 3; ++k) {
    if (!(s.domain.hi[k] > s.domain.lo[k]))
      d.fail("hi", fmt::format("the domain is empty in {}: hi = {} is not above lo = {}", "xyz"[k],
                               format_quantity(s.domain.hi[k], dim::length),
                               format_quantity(s.domain.lo[k], dim::length)));
    if (!std::isfinite(s.domain.hi[k] - s.domain.lo[k]))
      d.fail("hi", fmt::format("the domain's size in {} overflows", "xyz"[k]));
  }
  for (const std::string& axis : d.names("periodic")) s.domain.periodic[axis[0] - 'x'] = true;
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
      top.fail("materials", fmt::format("'{}' is not a table [materials.{}]", name, name));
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
    s.add_material(mat);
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
    if (spacing > 2 * a * (1 + 1e-12))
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
    if (!(d > 0 && d <= 2 * a * (1 + 1e-9)))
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
  if (static_cast<double>(s.beads.size() + more) > kMaxCaseBeads)
    f.fail("radius", fmt::format("{} more beads would make {}, more than the {:.0e} a case file may "
                                 "list (generate larger scenes)",
                                 more, s.beads.size() + more, kMaxCaseBeads));
}

// After beads from `first` on joined with section `f`'s radius: their mass and inertia (ρπa²ℓ
// or 4/3ρπa³, and ⅖ma²) finite and positive, which absurd radii overflow or underflow.
void check_bead_masses(const Section& f, const System& s, size_t first) {
  for (size_t k = first; k < s.beads.size(); ++k) {
    const double m = s.beads.mass[k], I = s.beads.inertia[k];
    if (!(m > 0 && I > 0 && std::isfinite(m) && std::isfinite(I)))
      f.fail("radius", fmt::format("a radius of {} gives beads of mass {:.3g} kg and inertia {:.3g} "
                                   "kg m^2, outside the range of a double",
                                   format_quantity(s.beads.radius[k], dim::length), m, I));
  }
}

void read_fibres(Section& top, System& s, const std::vector<std::string>& materials,
                 toml::table& out) {
  toml::array resolved;
  for (const toml::node& entry : top.tables("fibres")) {
    Section f(*entry.as_table(), case_table("fibres"), "fibres");
    const int material = static_cast<int>(f.choice("material", materials));
    const double a = f.quantity("radius");
    const std::vector<Vec3> centres = fibre_centres(f, a);
    const Vec3 velocity = f.vector("velocity");
    const std::vector<int64_t> fixed = f.indices("fixed_beads");
    const int first = static_cast<int>(s.beads.size()), n = static_cast<int>(centres.size());
    check_bead_count(f, s, centres.size());
    s.add_fibre(centres, a, material, f.boolean("mass_correction"));
    check_bead_masses(f, s, first);
    for (int k = first; k < first + n; ++k) s.beads.v[k] = velocity;
    for (int64_t i : fixed) {
      if (i < -n || i >= n)
        f.fail("fixed_beads", fmt::format("bead {} does not exist: the fibre has {} beads", i, n));
      s.beads.make_kinematic(first + static_cast<int>(i < 0 ? n + i : i));
    }
    resolved.push_back(std::move(f.resolved));
  }
  out.insert("fibres", std::move(resolved));
}

void read_spheres(Section& top, System& s, const std::vector<std::string>& materials,
                  toml::table& out) {
  toml::array resolved;
  for (const toml::node& entry : top.tables("spheres")) {
    Section g(*entry.as_table(), case_table("spheres"), "spheres");
    const int material = static_cast<int>(g.choice("material", materials));
    const double a = g.quantity("radius");
    const Vec3 velocity = g.vector("velocity");
    const size_t first = s.beads.size();
    const std::vector<Vec3> positions = g.points("positions");
    check_bead_count(g, s, positions.size());
    for (const Vec3& x : positions) {
      s.add_fibre({x}, a, material);
      s.beads.v.back() = velocity;
    }
    check_bead_masses(g, s, first);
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
    wall.name = w.text("name", fmt::format("wall{}", s.walls.size()));
    wall.point = w.vector("point");
    wall.normal = w.vector("normal");
    if (wall.normal.norm() == 0) w.fail("normal", "the normal is zero");
    wall.velocity = w.vector("velocity");
    wall.material = static_cast<int>(w.choice("material", materials));
    s.walls.push_back(wall);
    resolved.push_back(std::move(w.resolved));
  }
  out.insert("walls", std::move(resolved));
}

void read_contact(Section& top, System& s, toml::table& out) {
  Section c(top.table("contact"), case_table("contact"), "contact");
  const NormalLaw laws[] = {NormalLaw::Hertz, NormalLaw::Linear, NormalLaw::None};  // as declared
  s.contact.normal = laws[c.choice("model")];
  s.contact.friction = c.boolean("friction");
  s.contact.exclusion_bonds = c.small_integer("exclusion_bonds");
  s.contact.skin = c.quantity_or_auto("skin").value_or(-1);
  out.insert("contact", std::move(c.resolved));
}

void read_integration(Section& top, System& s, toml::table& out) {
  Section i(top.table("integration"), case_table("integration"), "integration");
  const Scheme schemes[] = {Scheme::SymplecticEuler, Scheme::VelocityVerlet};  // as declared
  IntegrationSettings& in = s.integration;
  in.scheme = schemes[i.choice("scheme")];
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
  out.insert("integration", std::move(i.resolved));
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

// toml++ builds nested tables recursively, and a dotted key or header of ~10⁵ parts overflows
// the stack (its own limit, 256, covers nested arrays and inline tables only). Dotted chains
// outside strings and comments are counted here first: a case nests 3 deep, 64 is refused.
void check_key_depth(std::string_view text, const std::string& file_name) {
  constexpr int kMaxDepth = 64;
  const auto bare = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  };
  int line = 1, dots = 0;
  bool in_chain = false;  // after a key part or a dot of the current chain
  for (size_t k = 0; k < text.size(); ++k) {
    const char c = text[k];
    if (c == '\n') ++line;
    if (c == '#') {  // comment: to the end of the line
      while (k + 1 < text.size() && text[k + 1] != '\n') ++k;
    } else if (c == '"' || c == '\'') {  // a string, single- or multi-line, is one key part
      const std::string_view quote = text.substr(k, text.substr(k, 3) == std::string(3, c) ? 3 : 1);
      size_t end = k + quote.size();
      while (end < text.size() && text.substr(end, quote.size()) != quote) {
        if (text[end] == '\n') ++line;
        end += (c == '"' && text[end] == '\\') ? 2 : 1;
      }
      k = std::min(text.size(), end + quote.size()) - 1;
      in_chain = true;
      continue;
    } else if (c == '.' && in_chain) {
      if (++dots > kMaxDepth)
        throw Error(fmt::format("{}:{}: a dotted key nests deeper than {} tables", file_name,
                                line, kMaxDepth));
      continue;
    } else if (bare(c) || ((c == ' ' || c == '\t') && in_chain)) {
      in_chain = true;
      continue;
    }
    in_chain = false;
    dots = 0;
  }
}

}  // namespace

Case parse_case(std::string_view text, const std::string& file_name) {
  check_key_depth(text, file_name);
  toml::table doc;
  try {
    doc = toml::parse(text, std::string_view(file_name));
  } catch (const toml::parse_error& e) {
    throw Error(fmt::format("{}:{}: TOML syntax error: {}", file_name, e.source().begin.line,
                            e.description()));
  }
  Case c;
  c.file = file_name;
  Section top(doc, case_table(""), "");
  System& s = c.system;
  toml::table& out = c.resolved;
  s.gravity = top.vector("gravity");
  out = std::move(top.resolved);
  read_domain(top, s, out);
  const std::vector<std::string> materials = read_materials(top, s, out);
  read_fibres(top, s, materials, out);
  read_spheres(top, s, materials, out);
  read_walls(top, s, materials, out);
  read_contact(top, s, out);
  read_integration(top, s, out);
  c.output = read_output(top, out);
  std::vector<std::string> provided;
  if (s.beads.size() > 0) provided.push_back("beads");
  if (s.bonds.size() > 0) provided.push_back("fibres");
  toml::array stages;
  c.stages = plan_stages(top.tables("stages"), provided, stages);
  if (s.beads.size() == 0 && (c.stages.empty() || c.stages.front().type->name != "generate"))
    throw Error(fmt::format("{}: the scene has no beads: add [[fibres]] or [[spheres]], or start "
                            "the stages with a generate stage", file_name));
  out.insert("stages", std::move(stages));
  return c;
}

Case read_case(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(fmt::format("{}: cannot read the case file", path));
  std::ostringstream text;
  text << in.rdbuf();
  return parse_case(text.str(), path);
}

std::string Case::resolved_toml() const { return to_toml(resolved); }

void Case::set_up() {
  try {
    if (!stages.empty()) stages.front().stage->build(system);
    system.set_up();
  } catch (const Error& e) {
    throw Error(fmt::format("{}: setting up the scene: {}", file, e.what()));
  }
}

}  // namespace fibredem
