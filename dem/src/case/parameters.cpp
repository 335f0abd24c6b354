// The declarations of every case-file table (docs/parameters.md is generated from them). Defaults
// come from the C++ structs they fill, so each has one source of truth.
#include "fibredem/case/case_file.hpp"
#include "fibredem/interactions/contact.hpp"
#include "fibredem/integrate/integration.hpp"
#include "fibredem/stages/stage.hpp"
#include <fmt/format.h>

namespace fibredem {

namespace {

using T = Parameter::Type;
using B = Parameter::Bound;

std::string literal(double v) {
  return std::isinf(v) ? (v > 0 ? "inf" : "-inf") : fmt::format("{}", v);
}
std::string literal(int v) { return fmt::format("{}", v); }

std::vector<TableSchema> declare() {
  const Material m;
  const ContactSettings c;
  const IntegrationSettings in;
  return {
      {"",
       "top level",
       "Tables of the case and the body force.",
       {{"base", T::Text, dim::none, "\"\"",
         "a case file this one extends, relative to this file: its keys, with this file's merged "
         "in (docs/case_files.md, Bases)"},
        {"remove", T::Names, dim::none, "[]",
         "dotted paths of the base deleted before the merge (\"stages.deposit.fluid_velocity\")"},
        {"gravity", T::Vector, dim::acceleration, "[0, 0, 0]", "body acceleration on every bead"},
        {"domain", T::Table, dim::none, kRequired, "the simulation box"},
        {"materials", T::Table, dim::none, kRequired, "materials by name, [materials.NAME]"},
        {"fibres", T::Tables, dim::none, "[]", "fibres: bead chains joined by beam bonds"},
        {"spheres", T::Tables, dim::none, "[]", "loose beads (granular scenes)"},
        {"contact", T::Table, dim::none, "{}", "the contact law"},
        {"walls", T::Tables, dim::none, "[]", "plane walls"},
        {"meshes", T::Tables, dim::none, "[]", "triangle-mesh walls read from STL files"},
        {"integration", T::Table, dim::none, "{}", "time stepping and damping"},
        {"parallel", T::Table, dim::none, "{}", "how a run on MPI ranks cuts the box"},
        {"output", T::Table, dim::none, "{}", "what each stage writes and when"},
        {"stages", T::Tables, dim::none, kRequired, "the stage chain, run in order"}}},
      {"domain",
       "[domain]",
       "The simulation box (minimum image in the periodic directions).",
       {{"lo", T::Vector, dim::length, kRequired, "lower corner"},
        {"hi", T::Vector, dim::length, kRequired, "upper corner, above lo in every direction"},
        {"periodic", T::Names, dim::none, "[]", "periodic directions", B::None, {"x", "y", "z"}}}},
      {"materials.NAME",
       "[materials.NAME]",
       "A material of fibres, spheres or walls (thesis §4.1), named by NAME.",
       {{"density", T::Quantity, dim::density, literal(m.density), "density ρ", B::Positive},
        {"youngs_modulus", T::Quantity, dim::pressure, literal(m.youngs_modulus),
         "axial modulus E: bond stiffness k_n = EA/ℓ, k_b = EI/ℓ", B::Positive},
        {"poisson_ratio", T::Quantity, dim::none, literal(m.poisson_ratio),
         "Poisson's ratio ν (Hertz contact, Mindlin tangential stiffness), at most 0.5",
         B::NonNegative},
        {"shear_modulus", T::Quantity, dim::pressure, "= youngs_modulus / (2 (1 + poisson_ratio))",
         "shear modulus G: bond stiffness k_s = κGA/ℓ, k_t = GJ/ℓ", B::Positive},
        {"transverse_modulus", T::Quantity, dim::pressure, "= youngs_modulus",
         "transverse modulus E_t: contact stiffness across the fibre", B::Positive},
        {"shear_coefficient", T::Quantity, dim::none, literal(m.shear_coefficient),
         "Timoshenko shear coefficient κ of the section", B::Positive},
        {"restitution", T::Quantity, dim::none, literal(m.restitution),
         "normal coefficient of restitution e (contact damping)", B::Fraction},
        {"friction", T::Quantity, dim::none, literal(m.friction), "Coulomb coefficient μ",
         B::NonNegative},
        {"bond_damping", T::Quantity, dim::none, literal(m.bond_damping),
         "damping ratio ζ of the fibre's own bonds", B::NonNegative},
        {"normal_strength", T::Quantity, dim::force, literal(m.normal_strength),
         "tensile strength F_r0 of a fibre bond (inf: unbreakable)", B::Positive},
        {"shear_strength", T::Quantity, dim::force, literal(m.shear_strength),
         "shear strength F_s0 of a fibre bond", B::Positive},
        {"bending_strength", T::Quantity, dim::moment, literal(m.bending_strength),
         "bending strength Γ_b0 of a fibre bond", B::Positive},
        {"twist_strength", T::Quantity, dim::moment, literal(m.twist_strength),
         "twist strength Γ_t0 of a fibre bond", B::Positive}}},
      {"fibres",
       "[[fibres]]",
       "A fibre: a chain of beads of radius a joined by beam bonds.",
       {{"material", T::Text, dim::none, kRequired, "the NAME of a [materials.NAME]"},
        {"radius", T::Quantity, dim::length, kRequired, "fibre radius a", B::Positive},
        {"points", T::Points, dim::length, "= one of points, beads",
         "polyline the fibre follows; beads are placed along it at equal arc-length spacing "
         "≤ bead_spacing, ends included, so curl and kinks persist"},
        {"beads", T::Points, dim::length, "= one of points, beads",
         "explicit bead centres, consecutive ones at most 2a apart"},
        {"bead_spacing", T::Quantity, dim::length, "= 2 radius",
         "largest arc length between beads along points, at most 2 radius", B::Positive},
        {"velocity", T::Vector, dim::velocity, "[0, 0, 0]", "initial velocity of every bead"},
        {"fixed_beads", T::Indices, dim::none, "[]",
         "kinematic beads (they keep their initial velocity: clamped when it is zero); "
         "negative indices count from the end, -1 is the last bead"},
        {"mass_correction", T::Boolean, dim::none, "true",
         "beads carry the cylinder's mass per length ρπa² (thesis §4.1); false: solid spheres"}}},
      {"spheres",
       "[[spheres]]",
       "Loose beads of one radius and material.",
       {{"material", T::Text, dim::none, kRequired, "the NAME of a [materials.NAME]"},
        {"radius", T::Quantity, dim::length, kRequired, "sphere radius", B::Positive},
        {"positions", T::Points, dim::length, kRequired, "centres"},
        {"velocity", T::Vector, dim::velocity, "[0, 0, 0]", "initial velocity of every sphere"}}},
      {"contact",
       "[contact]",
       "Bead–bead and bead–wall contact (docs/model.md §4).",
       {choice_key("model", normal_laws(), "normal law"),
        {"friction", T::Boolean, dim::none, c.friction ? "true" : "false",
         "tangential spring with Coulomb limit and per-contact history"},
        choice_key("tangential", tangential_laws(), "Coulomb limit"),
        {"exclusion_bonds", T::Integer, dim::none, literal(c.exclusion_bonds),
         "beads of one fibre within this many bonds never touch", B::NonNegative},
        {"skin",
         T::Quantity,
         dim::length,
         "\"auto\"",
         "Verlet list skin; auto: 0.3 × the smallest bead radius",
         B::Positive,
         {"auto"}}}},
      {"walls",
       "[[walls]]",
       "A plane wall with prescribed velocity.",
       {{"name", T::Text, dim::none, "= wall<k>, k its place in the list", "name in the output"},
        {"point", T::Vector, dim::length, kRequired, "a point of the plane at t = 0"},
        {"normal", T::Vector, dim::none, kRequired, "normal pointing into the domain"},
        {"velocity", T::Vector, dim::velocity, "[0, 0, 0]", "prescribed velocity"},
        {"material", T::Text, dim::none, kRequired, "the NAME of a [materials.NAME]"}}},
      {"meshes",
       "[[meshes]]",
       "A rigid triangle-mesh wall from an STL file (ASCII or binary) with a prescribed rigid "
       "motion: the centre moves with `velocity`, the mesh turns about it with "
       "`angular_velocity` (docs/model.md §4, mesh walls).",
       {{"name", T::Text, dim::none, "= mesh<k>, k its place in the list", "name in the output"},
        {"file", T::Text, dim::none, kRequired, "the STL file, relative to the case file"},
        {"unit", T::Quantity, dim::length, "\"1 m\"", "the length of one STL coordinate unit",
         B::Positive},
        {"offset", T::Vector, dim::length, "[0, 0, 0]", "added to every vertex (after `unit`)"},
        {"centre", T::Vector, dim::length, "= the mean of the vertices",
         "the centre of rotation at t = 0"},
        {"velocity", T::Vector, dim::velocity, "[0, 0, 0]", "prescribed velocity of the centre"},
        {"angular_velocity", T::Vector, dim::angular_velocity, "[0, 0, 0]",
         "prescribed angular velocity about the centre (its axis and rate)"},
        {"material", T::Text, dim::none, kRequired, "the NAME of a [materials.NAME]"}}},
      {"integration",
       "[integration]",
       "Time stepping, damping and the stability monitor (docs/model.md, docs/stability.md).",
       {choice_key("scheme", schemes(), "the integrator"),
        {"dt",
         T::Quantity,
         dim::time,
         "\"auto\"",
         "time step; auto: safety × the critical step; a dt above the critical step is an error",
         B::Positive,
         {"auto"}},
        {"safety", T::Quantity, dim::none, literal(in.safety),
         "fraction of the critical step used when dt is auto, in (0, 1]", B::PositiveFraction},
        {"global_damping", T::Quantity, dim::rate, literal(in.global_damping),
         "mass-proportional damping α: F −= α m v, T −= α I ω (as ESyS)", B::NonNegative},
        {"local_damping", T::Quantity, dim::none, literal(in.local_damping),
         "non-viscous damping α_l: F_k −= α_l |F_k| sign(v_k) (Cundall)", B::Fraction},
        {"check_every", T::Integer, dim::none, literal(in.check_every),
         "steps between stability checks (0: never)", B::NonNegative},
        {"max_step_fraction", T::Quantity, dim::none, literal(in.max_step_fraction),
         "a bead moving more than this × its radius in one step is unstable", B::Positive},
        {"sort_every", T::Integer, dim::none, literal(in.sort_every),
         "steps between spatial sorts of the beads (0: never)", B::NonNegative},
        {"threads", T::Integer, dim::none, literal(in.threads),
         "OpenMP threads of the force, neighbour and integration loops (0: OMP_NUM_THREADS if "
         "set, else 1); a run repeats bit for bit at a given count, counts differ by round-off",
         B::NonNegative},
        {"bond_substeps", T::Integer, dim::none, literal(in.bond_substeps),
         "multiple time stepping (r-RESPA): bonds on dt / bond_substeps, all else on dt; auto dt "
         "is then safety × the other forces' critical step, at most bond_substeps × safety × "
         "the bonds' and π/3 of the bonds' (resonance); > 1 needs symplectic_euler and no "
         "local_damping",
         B::Positive}}},
      {"parallel",
       "[parallel]",
       "How a run on MPI ranks (fibrenet run --np N, docs/parallel.md) cuts the box; the same "
       "results at any setting, to round-off.",
       {choice_key("balance", balances(), "the partition"),
        {"imbalance", T::Quantity, dim::none, literal(Decomposition().imbalance),
         "rcb: new cuts at a list build when the largest part would exceed this × the mean, at "
         "least 1",
         B::Positive},
        choice_key("weights", weightings(), "rcb: what the parts share equally"),
        {"bricks_x", T::Integer, dim::none, "0",
         "bricks: the bricks along x (0: chosen for the least boundary); must divide the ranks",
         B::NonNegative},
        {"bricks_y", T::Integer, dim::none, "0", "bricks: the bricks along y (0: chosen)",
         B::NonNegative}}},
      {"output",
       "[output]",
       "What each stage writes to DIR/<stage>.h5 (DIR: fibrenet run --output), and when.",
       {{"snapshot_every", T::Quantity, dim::time, "0",
         "time between snapshots (0: at the start and end of each stage only)", B::NonNegative},
        {"timeseries_every",
         T::Quantity,
         dim::time,
         "\"auto\"",
         "time between rows of energies by mode and wall forces; auto: 200 rows per stage",
         B::Positive,
         {"auto"}},
        {"checkpoint_every", T::Quantity, dim::time, "0",
         "time between checkpoints DIR/<stage>.partial.checkpoint.h5 within a stage (0: none); "
         "every stage ends with DIR/<stage>.checkpoint.h5",
         B::NonNegative}}},
      stage_common_schema(),
  };
}

}  // namespace

const std::vector<TableSchema>& case_schema() {
  static const std::vector<TableSchema> all = declare();
  return all;
}

const TableSchema& case_table(std::string_view path) {
  for (const TableSchema& t : case_schema())
    if (t.path == path) return t;
  throw std::logic_error(fmt::format("no case table '{}' is declared", path));
}

}  // namespace fibredem
