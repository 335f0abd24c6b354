// The process and testing stages, end to end through case files: terminal
// velocity of a fibre under the embedded drag, pressing to a thickness, restart from a stage,
// determinism, a single fibre between grips (EA/L) and a bonded joint breaking at its strength.
#include "fibredem/case/case_file.hpp"
#include "fibredem/interactions/embedded_flow.hpp"
#include "fibredem/io/output.hpp"
#include "fibredem/state/doctor_blade.hpp"
#include "stl_fixture.hpp"
#include "fibrecfd/segment_drag.hpp"
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sstream>
#include <hdf5/serial/hdf5.h>

using namespace fibredem;
namespace fs = std::filesystem;

namespace {

fs::path run_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("fibrenet_stages_" + name);
  fs::remove_all(dir);
  return dir;
}

void run(const std::string& text, const fs::path& dir, const std::string& from = "") {
  std::FILE* quiet = std::fopen("/dev/null", "w");
  run_case(parse_case(text, "case.toml"), {dir.string(), from}, quiet);
  std::fclose(quiet);
}

double curve_attribute(const fs::path& file, const std::string& name,
                       const char* group = "/curve") {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  double v = std::nan("");
  if (f >= 0) {
    const hid_t a = H5Aopen_by_name(f, group, name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
    if (a >= 0) {
      H5Aread(a, H5T_NATIVE_DOUBLE, &v);
      H5Aclose(a);
    }
    H5Fclose(f);
  }
  return v;
}

std::vector<double> curve_column(const fs::path& file, const std::string& name) {
  std::vector<double> v;
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return v;
  const hid_t d = H5Dopen2(f, ("/curve/" + name).c_str(), H5P_DEFAULT);
  if (d >= 0) {
    const hid_t sp = H5Dget_space(d);
    v.resize(static_cast<size_t>(H5Sget_simple_extent_npoints(sp)));
    H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    H5Sclose(sp);
    H5Dclose(d);
  }
  H5Fclose(f);
  return v;
}

// A box with the wire, the pulp and the linear contact law; kScene adds fibres generated in a
// slab above the wire.
const char* kBox = R"(
[domain]
lo = [0, 0, "-0.05 mm"]
hi = ["0.6 mm", "0.6 mm", "0.4 mm"]
periodic = ["x", "y"]

[materials.pulp]
youngs_modulus = "30 GPa"
transverse_modulus = "1.1 GPa"
friction = 0.3

[[walls]]
name = "wire"
point = [0, 0, 0]
normal = [0, 0, 1]
material = "pulp"

[contact]
model = "linear"

[integration]
global_damping = "5000 1/s"
)";
const std::string kScene = std::string(kBox) + R"(
[[stages]]
type = "generate"
steps = 1
fibre_count = 6
slab_bottom = "0.02 mm"
slab_top = "0.12 mm"
seed = 3
[[stages.furnish]]
material = "pulp"
width = "20 um"
length = "0.4 mm"
shape_factor = 0.9
)";

// Three 2-bead fibres stacked on the floor, touching (60 µm), frictionless and heavily damped;
// transverse_modulus sets their contact stiffness.
std::string stack_scene(const std::string& transverse_modulus) {
  return R"(
[domain]
lo = [0, 0, 0]
hi = ["0.2 mm", "0.2 mm", "0.2 mm"]
periodic = ["x", "y"]

[materials.pulp]
transverse_modulus = ")" +
         transverse_modulus + R"("
friction = 0

[[walls]]
name = "floor"
point = [0, 0, 0]
normal = [0, 0, 1]
material = "pulp"

[contact]
model = "linear"

[integration]
global_damping = "3e6 1/s"

[[fibres]]
material = "pulp"
radius = "10 um"
beads = [["90 um", "100 um", "10 um"], ["110 um", "100 um", "10 um"]]
[[fibres]]
material = "pulp"
radius = "10 um"
beads = [["90 um", "100 um", "30 um"], ["110 um", "100 um", "30 um"]]
[[fibres]]
material = "pulp"
radius = "10 um"
beads = [["90 um", "100 um", "50 um"], ["110 um", "100 um", "50 um"]]
)";
}

}  // namespace

// A horizontal (broadside) and a vertical (end-on) straight fibre sink in water at the
// slender-body velocity U = (1 − ρ_f/ρ_p) m g / (ξ L); tolerance 1 %. Their ratio U∥/U⊥ is
// slender-body theory's 2(ln p + γ_t)/(ln p + γ_n) (< 5 %).
TEST(EmbeddedFlow, FibreSinksAtSlenderBodyVelocity) {
  double U[2];
  for (int vertical = 0; vertical < 2; ++vertical) {
    System s;
    Material m;
    m.density = 1500;
    const int mat = s.edit().add_material(m);
    const double a = 10e-6, l = 2 * a;
    std::vector<Vec3> c;
    for (int k = 0; k < 21; ++k) c.push_back(vertical ? Vec3(0, 0, k * l) : Vec3(k * l, 0, 0));
    s.edit().add_fibre(c, a, mat);
    s.edit().scale_mass(
        1e-2);  // a hundredth of the inertia: the same terminal state, reached sooner
    s.edit_contact().normal = NormalLaw::None;
    s.edit().domain.lo = Vec3::Constant(-1e-2);
    s.edit().domain.hi = Vec3::Constant(1e-2);
    s.edit().gravity = Vec3(0, 0, -9.81);
    EmbeddedFlow water;
    water.density = 998;
    water.viscosity = 1e-3;
    s.push_force_hook(embedded_flow_hook(s.scene(), water));
    s.set_up();
    s.run(200000);
    double vz = 0;
    for (const Vec3& v : s.scene().beads.v) vz += v.z() / s.scene().beads.size();
    const double L = 20 * l, p = L / (2 * a);
    const auto xi = fibrecfd::slender_body_resistance(water.viscosity, p);
    const double weight = s.scene().mass_total() * 9.81 * (1 - water.density / m.density);
    const double expected = weight / ((vertical ? xi.xi_t : xi.xi_n) * L);
    EXPECT_NEAR(-vz / expected, 1.0, 1e-2) << (vertical ? "end-on" : "broadside");
    U[vertical] = -vz;
  }
  EXPECT_NEAR(U[1] / U[0] / fibrecfd::sedimentation_velocity_ratio(20.0), 1.0, 5e-2);
}

// The deposit's pressure drop (G11) is its drag per area: a straight fibre of 11 beads (p = 10),
// held still across a slow water flow (Re = 5e-4) in a periodic 1 mm × 1 mm box, has the
// slender-body drag L ξ_n U (G8), alone in the box so without the mat's branch; tolerance 1e-9.
TEST(Stages, DepositWritesThePressureDropOfItsDrag) {
  const fs::path dir = run_dir("pressure_drop");
  std::string beads, fixed;
  for (int k = 0; k <= 10; ++k) {
    beads += fmt::format("{}[{}, 0.5e-3, 0.5e-3]", k ? ", " : "", 0.4e-3 + k * 20e-6);
    fixed += fmt::format("{}{}", k ? ", " : "", k);
  }
  run(fmt::format(R"([domain]
lo = [0, 0, 0]
hi = ["1 mm", "1 mm", "1 mm"]
periodic = ["x", "y"]
[materials.pulp]
youngs_modulus = "30 GPa"
[[fibres]]
material = "pulp"
radius = "10 um"
beads = [{}]
fixed_beads = [{}]
[integration]
dt = "1 us"          # the beads are fixed: no interaction sets a step
[[stages]]
type = "deposit"
duration = "10 us"
min_duration = "10 us"
fluid_velocity = [0, 0, "-1 mm/s"]
fluid_density = "998 kg/m^3"
fluid_viscosity = "1e-3 Pa s"
buoyancy = false
)",
                  beads, fixed),
      dir);
  const double L = 10 * 20e-6, U = 1e-3;
  const double expected = L * fibrecfd::slender_body_resistance(1e-3, 10).xi_n * U / 1e-6;
  EXPECT_NEAR(curve_attribute(dir / "deposit.h5", "pressure_drop") / expected, 1.0, 1e-9);
}

// The press stage reaches its target gap, and the platen carries the load (stress > 0).
TEST(Stages, PressReachesTargetThickness) {
  const fs::path dir = run_dir("press");
  run(std::string(kScene) + R"(
[[stages]]
type = "press"
duration = "0.2 ms"
target_thickness = "40 um"
speed = "2 m/s"
release = false
)",
      dir);
  EXPECT_NEAR(curve_attribute(dir / "press.h5", "pressed_thickness") / 40e-6, 1.0, 1e-2);
  EXPECT_GT(curve_attribute(dir / "press.h5", "pressure_at_hold"), 0.0);
  const System s = checkpoint::load((dir / "press.checkpoint.h5").string());
  for (size_t i = 0; i < s.scene().beads.size(); ++i)
    EXPECT_LT(s.scene().beads.x[i].z(), 40e-6) << i;
}

namespace {

// A bowed fibre (an arc 30 µm high over 200 µm, ends on the floor, on a 0.3 mm square).
const char* kBowedFibre = R"(
[domain]
lo = [0, 0, 0]
hi = ["0.3 mm", "0.3 mm", "0.2 mm"]
periodic = ["x", "y"]

[materials.pulp]
youngs_modulus = "30 GPa"
transverse_modulus = "1 GPa"
friction = 0.3

[[walls]]
name = "floor"
point = [0, 0, 0]
normal = [0, 0, 1]
material = "pulp"

[contact]
model = "linear"

[integration]
global_damping = "2e5 1/s"

[[fibres]]
material = "pulp"
radius = "10 um"
beads = [["50.00 um", "150 um", "10.00 um"], ["66.67 um", "150 um", "17.76 um"], ["83.33 um", "150 um", "25.00 um"], ["100.00 um", "150 um", "31.21 um"], ["116.67 um", "150 um", "35.98 um"], ["133.33 um", "150 um", "38.98 um"], ["150.00 um", "150 um", "40.00 um"], ["166.67 um", "150 um", "38.98 um"], ["183.33 um", "150 um", "35.98 um"], ["200.00 um", "150 um", "31.21 um"], ["216.67 um", "150 um", "25.00 um"], ["233.33 um", "150 um", "17.76 um"], ["250.00 um", "150 um", "10.00 um"]]
)";

}  // namespace

// The bowed fibre pressed flat to a 25 µm gap and released slowly: elastic, it springs back to its
// bow (thickness > 1.5 × the gap); with set_shape the flattened shape is its stress-free shape and
// it stays flat (< 1.1 × the gap).
TEST(Stages, PressWithSetShapeKeepsTheFlattenedFibre) {
  double after[2];
  for (int set = 0; set < 2; ++set) {
    const fs::path dir = run_dir(set ? "press_set" : "press_elastic");
    run(std::string(kBowedFibre) + R"(
[[stages]]
type = "press"
duration = "3 ms"
target_thickness = "25 um"
speed = "0.2 m/s"
hold = "50 us"
release_speed = "0.05 m/s"
relax = "0.2 ms"
set_shape = )" +
            std::string(set ? "true" : "false") + "\n",
        dir);
    after[set] = curve_attribute(dir / "press.h5", "thickness_after");
    EXPECT_NEAR(curve_attribute(dir / "press.h5", "pressed_thickness") / 25e-6, 1.0, 1e-2);
  }
  EXPECT_GT(after[0], 1.5 * 25e-6) << "the elastic fibre should spring back";
  EXPECT_LT(after[1], 1.1 * 25e-6) << "the set fibre should stay flat";
}

// A press whose duration ends during the release is an error: the platen, still loaded, would be
// removed at once and the fibre spring back freely. Pressing the bowed fibre takes 125 µs and the
// hold 50 µs; it follows the platen up at 0.05 m/s for more than 12 µm (250 µs), so at the end of
// the 250 µs duration the platen still carries it. The stage's curve is written all the same.
TEST(Stages, PressRefusesToDropALoadedPlatenAtTheEndOfItsDuration) {
  const fs::path dir = run_dir("press_short");
  try {
    run(std::string(kBowedFibre) + R"(
[[stages]]
type = "press"
duration = "0.25 ms"
target_thickness = "25 um"
speed = "0.2 m/s"
hold = "50 us"
release_speed = "0.05 m/s"
)",
        dir);
    ADD_FAILURE() << "the press removed a loaded platen without an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("press: the duration ended before the release was done"),
              std::string::npos)
        << e.what();
  }
  EXPECT_NEAR(curve_attribute(dir / "press.h5", "pressed_thickness") / 25e-6, 1.0, 1e-2);
  EXPECT_GT(curve_column(dir / "press.h5", "stress").back(), 0.0);
}

namespace {

// The stack of three fibres (touching, 60 µm) pressed to 54 µm and held (release = false),
// bonded under the platen or not, then released by a press with neither target; `method`: keys
// of both presses. Returns the run's directory.
fs::path held_stack(const std::string& name, bool bonded, const std::string& method = "") {
  const fs::path dir = run_dir(name);
  run(stack_scene("1 GPa") + R"(
[[stages]]
type = "press"
duration = "1 ms"
target_thickness = "54 um"
speed = "0.02 m/s"
release = false
)" + method +
          std::string(bonded ? R"(
[[stages]]
type = "bond"
steps = 100
criterion = "gap"
gap = "0.1 um"
youngs_modulus = "10 GPa"
normal_strength = "1 N"
shear_strength = "1 N"
)"
                             : "") +
          R"(
[[stages]]
type = "press"
name = "release"
duration = "1 ms"
release_speed = "0.02 m/s"
relax = "0.1 ms"
)" + method,
      dir);
  return dir;
}

}  // namespace

// Bonding in the pressed state: the held stack released by a second press stage. Without bonds
// the contacts spring back to 60 µm; bonded under the held platen, the stack keeps the thickness
// it had under the platen (within 1 %; only the overlaps with the platen and floor recover).
TEST(Stages, BondedUnderTheHeldPlatenKeepsThePressedThickness) {
  double after[2], held = 0;
  for (int bonded = 0; bonded < 2; ++bonded) {
    const fs::path dir = held_stack(bonded ? "press_bonded" : "press_unbonded", bonded);
    after[bonded] = curve_attribute(dir / "release.h5", "thickness_after");
    held = curve_attribute(dir / "press.h5", "thickness_after");
  }
  EXPECT_LT(held, 0.95 * 60e-6);
  // A press with neither target only releases a held platen; without one it is refused.
  try {
    run(std::string(kScene) + "[[stages]]\ntype = \"press\"\nduration = \"1 us\"\n",
        run_dir("press_none"));
    ADD_FAILURE() << "a press with no target and no held platen ran";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("give target_thickness or target_pressure"),
              std::string::npos)
        << e.what();
  }
  EXPECT_NEAR(after[0] / 60e-6, 1.0, 1e-2) << "unbonded contacts spring back";
  EXPECT_NEAR(after[1] / held, 1.0, 1e-2) << "the bonds hold the pressed stack";
}

// Restart from a stage equals the uninterrupted chain, bit for bit, with and without bond
// sub-steps; the chain is deterministic.
TEST(Stages, RestartFromAStageEqualsTheUninterruptedChain) {
  for (const char* substeps : {"", "bond_substeps = 4\n"}) {
    std::string chain = std::string(kScene) + R"(
[[stages]]
type = "deposit"
duration = "20 us"
fluid_velocity = [0, 0, "-5 m/s"]

[[stages]]
type = "bond"
steps = 2000
criterion = "gap"
gap = "2 um"
youngs_modulus = "10 GPa"

[[stages]]
type = "dynamics"
steps = 3000
)";
    const std::string table = "[integration]\n";
    chain.insert(chain.find(table) + table.size(), substeps);
    SCOPED_TRACE(substeps);
    const fs::path a = run_dir("chain_a"), b = run_dir("chain_b");
    run(chain, a);
    run(chain, b);
    const System sa = checkpoint::load((a / "dynamics.checkpoint.h5").string());
    const System sb = checkpoint::load((b / "dynamics.checkpoint.h5").string());
    ASSERT_EQ(sa.scene().beads.size(), sb.scene().beads.size());
    EXPECT_EQ(std::memcmp(sa.scene().beads.x.data(), sb.scene().beads.x.data(),
                          sa.scene().beads.size() * sizeof(Vec3)),
              0)
        << "two runs of one case differ";
    run(chain, b, "bond");
    const System sr = checkpoint::load((b / "dynamics.checkpoint.h5").string());
    EXPECT_EQ(std::memcmp(sa.scene().beads.x.data(), sr.scene().beads.x.data(),
                          sa.scene().beads.size() * sizeof(Vec3)),
              0)
        << "--from bond differs from the uninterrupted chain";
    EXPECT_EQ(std::memcmp(sa.scene().beads.v.data(), sr.scene().beads.v.data(),
                          sa.scene().beads.size() * sizeof(Vec3)),
              0);
  }
}

namespace {

// One straight fibre along x (or two side by side in y, overlapping by `lap_um` µm beyond their
// one common bead pair, every touching pair bonded: lap_um / 20 + 1 bonds) between the tensile
// grips; no contacts matter. Strengths other than shear are infinite.
std::string strip(bool joint, double shear_strength, double scale, int lap_um = 0,
                  double max_strain = 2e-4, const std::string& record_strain = "1e-6") {
  std::string text = R"(
[domain]
lo = [0, 0, 0]
hi = ["0.62 mm", "0.2 mm", "0.2 mm"]
periodic = ["x", "y"]

[materials.pulp]
youngs_modulus = "30 GPa"
friction = 0

[contact]
model = "linear"

[integration]
global_damping = "2e5 1/s"
)";
  if (!joint) {
    text += R"(
[[fibres]]
material = "pulp"
radius = "10 um"
points = [["0.01 mm", "0.1 mm", "0.1 mm"], ["0.61 mm", "0.1 mm", "0.1 mm"]]
)";
  } else {
    text += R"(
[[fibres]]
material = "pulp"
radius = "10 um"
points = [["0.01 mm", "0.1 mm", "0.1 mm"], ["0.31 mm", "0.1 mm", "0.1 mm"]]

[[fibres]]
material = "pulp"
radius = "10 um"
points = [[")" +
            std::to_string(310 - lap_um) +
            R"( um", "0.1198 mm", "0.1 mm"], ["0.61 mm", "0.1198 mm", "0.1 mm"]]

[[stages]]
type = "bond"
steps = 1
youngs_modulus = "30 GPa"
handover = false                 # the placed overlap is no load: the joint starts unloaded
shear_strength = ")" +
            std::to_string(shear_strength) + R"( N"
strength_scale = )" +
            std::to_string(scale) + "\n";
  }
  text += R"(
[[stages]]
type = "tensile"
duration = "1 ms"
strain_rate = "10 1/s"
max_strain = )" +
          std::to_string(max_strain) + "\nrecord_strain = " + record_strain + R"(
grip_length = "0.1 mm"
)";
  return text;
}

// Runs the joint of strip() and returns its tensile stage file.
fs::path run_joint(const std::string& name, double shear_strength, double scale, int lap_um = 0,
                   double max_strain = 2e-4) {
  const fs::path dir = run_dir(name);
  run(strip(true, shear_strength, scale, lap_um, max_strain), dir);
  return dir / "tensile.h5";
}

// The peak grip force of a tensile test: strength × width × thickness.
double peak_force(const fs::path& tensile) {
  return curve_attribute(tensile, "strength") * curve_attribute(tensile, "width") *
         curve_attribute(tensile, "thickness");
}

}  // namespace

// A single fibre between the grips: the sheet modulus × width × thickness is the fibre's EA
// (the gauge carries the whole load); tolerance 2 %.
TEST(Stages, SingleFibreBetweenGripsGivesEA) {
  const fs::path dir = run_dir("fibre_grips");
  run(strip(false, 0, 1), dir);
  const double a = 10e-6, EA = 30e9 * kPi * a * a;
  const double E = curve_attribute(dir / "tensile.h5", "modulus");
  const double area = curve_attribute(dir / "tensile.h5", "width") *
                      curve_attribute(dir / "tensile.h5", "thickness");
  EXPECT_NEAR(E * area / EA, 1.0, 2e-2);
}

// With `relax` the sheet rests between the still grips before the pull: the curve starts that
// much later (within a step) and the fibre still gives EA.
TEST(Stages, TensileRestsBeforeThePull) {
  const fs::path dir = run_dir("fibre_rest");
  run(strip(false, 0, 1) + "relax = \"50 us\"\n", dir);
  const auto time = curve_column(dir / "tensile.h5", "time");
  ASSERT_FALSE(time.empty());
  EXPECT_NEAR(time[0], 50e-6, 1e-8);
  const double E = curve_attribute(dir / "tensile.h5", "modulus");
  const double area = curve_attribute(dir / "tensile.h5", "width") *
                      curve_attribute(dir / "tensile.h5", "thickness");
  EXPECT_NEAR(E * area / (30e9 * kPi * 1e-10), 1.0, 2e-2);
}

// The tensile stage's density is the network's (the height profile over the sheet's own box, not
// the box lengthened for the stretch): within 3 % of the bonded network's before the test. The six
// fibres do not join the grips, so the stage reports no modulus, but it has written the density.
TEST(Stages, TensileDensityIsTheNetworks) {
  const fs::path dir = run_dir("tensile_density");
  EXPECT_THROW(run(std::string(kScene) + R"(
[[stages]]
type = "bond"
steps = 100
criterion = "gap"
gap = "5 um"
youngs_modulus = "10 GPa"

[[stages]]
type = "tensile"
duration = "0.1 ms"
strain_rate = "10 1/s"
max_strain = 1e-4
record_strain = 5e-5
)",
                   dir),
               Error);
  const double before = curve_attribute(dir / "bond.h5", "density", "/structure");
  ASSERT_GT(before, 0.0);
  EXPECT_NEAR(curve_attribute(dir / "tensile.h5", "density") / before, 1.0, 3e-2);
}

// Two fibres side by side between the grips, touching but never bonded (frictionless): nothing
// carries the pull from one grip to the other, so the stage reports no modulus or strength. It
// stops with an error naming the reason, and its file keeps the curve's starting point.
TEST(Stages, TensileRefusesASpecimenNotConnectedBetweenTheGrips) {
  const fs::path dir = run_dir("unbonded_lap");
  std::string text = strip(true, 2e-4, 1, 100);
  text.erase(text.find("[[stages]]\ntype = \"bond\""),
             text.find("[[stages]]\ntype = \"tensile\"") -
                 text.find("[[stages]]\ntype = \"bond\""));
  ASSERT_EQ(text.find("bond\""), std::string::npos);
  try {
    run(text, dir);
    ADD_FAILURE() << "the tensile stage reported figures of a specimen in two pieces: modulus "
                  << curve_attribute(dir / "tensile.h5", "modulus") << " Pa";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("tensile: no modulus or strength"), std::string::npos) << what;
    EXPECT_NE(what.find("not connected between the grips"), std::string::npos) << what;
  }
  EXPECT_EQ(curve_column(dir / "tensile.h5", "strain").size(), 1u);
  EXPECT_GT(curve_attribute(dir / "tensile.h5", "thickness"), 0.0);
  EXPECT_TRUE(std::isnan(curve_attribute(dir / "tensile.h5", "modulus")));
  EXPECT_TRUE(std::isnan(curve_attribute(dir / "tensile.h5", "strength")));
}

// A specimen that is not at rest when the pull begins: the bowed fibre pressed flat beside a
// straight one on the floor, bonded to it with weak bonds under the held platen, then tested. The
// tensile stage removes the platen, the bowed fibre springs back during the rest between the still
// grips and breaks the bonds: the stage reports no modulus or strength, and says why.
TEST(Stages, TensileRefusesASpecimenComingApartDuringItsRest) {
  const fs::path dir = run_dir("tensile_springing");
  try {
    run(std::string(kBowedFibre) + R"(
[[fibres]]
material = "pulp"
radius = "10 um"
points = [["20 um", "169.8 um", "10 um"], ["280 um", "169.8 um", "10 um"]]

[[stages]]
type = "press"
duration = "1 ms"
target_thickness = "25 um"
speed = "0.2 m/s"
release = false

[[stages]]
type = "bond"
steps = 100
criterion = "gap"
gap = "2 um"
youngs_modulus = "10 GPa"
normal_strength = "1 mN"
shear_strength = "1 mN"
bending_strength = "1e-9 N m"
twist_strength = "1e-9 N m"

[[stages]]
type = "tensile"
duration = "0.5 ms"
strain_rate = "10 1/s"
max_strain = 1e-3
record_strain = 1e-4
relax = "50 us"
)",
        dir);
    ADD_FAILURE() << "the tensile stage reported figures of a sheet coming apart: modulus "
                  << curve_attribute(dir / "tensile.h5", "modulus") << " Pa";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("tensile: no modulus or strength: the specimen was not "
                                         "at rest"),
              std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(std::isnan(curve_attribute(dir / "tensile.h5", "modulus")));
  ASSERT_FALSE(curve_column(dir / "tensile.h5", "broken_bonds").empty());
  EXPECT_GT(curve_column(dir / "tensile.h5", "broken_bonds")[0], 0.0);
}

// A lap joint of two fibres held by one fibre–fibre bond fails when the grip force reaches the
// bond's shear strength (the only finite one), and the strength scales linearly with the bond
// strength factor (thesis §6). Tolerance 3 %.
TEST(Stages, BondedJointBreaksAtItsStrengthAndScalesWithTheFactor) {
  const double Fs0 = 2e-4;
  double force[2];
  for (int k = 0; k < 2; ++k) {
    const double scale = k == 0 ? 1.0 : 2.0;
    force[k] = peak_force(run_joint("joint" + std::to_string(k), Fs0, scale));
    EXPECT_NEAR(force[k] / (scale * Fs0), 1.0, 3e-2) << "scale " << scale;
  }
  EXPECT_NEAR(force[1] / force[0], 2.0, 2 * 3e-2);
}

// A lap joint of six bonds in a row: they share the load unequally (the end bonds most), the
// joint fails by a cascade of bond breaks starting below 6 F_s0, and with only bonds breaking
// its strength doubles exactly when the bond strength factor doubles (a linear network loaded
// quasi-statically; thesis §6, l ≈ 1). Measured: 2.75 F_s0, ratio 1.987; tolerance 1 %.
TEST(Stages, LapJointStrengthScalesLinearlyWithTheBondStrengthFactor) {
  const double Fs0 = 2e-4;
  double force[2];
  for (int k = 0; k < 2; ++k) {
    const double scale = k == 0 ? 1.0 : 2.0;
    const fs::path f = run_joint("lap" + std::to_string(k), Fs0, scale, 100, 2e-3);
    force[k] = peak_force(f);
    const auto broken = curve_column(f, "broken_bonds"),
               fibre = curve_column(f, "broken_fibre_bonds");
    ASSERT_FALSE(broken.empty());
    EXPECT_GE(broken.back(), 2.0) << "scale " << scale;
    EXPECT_EQ(fibre.back(), 0.0) << "a fibre bond broke";
    EXPECT_GT(force[k] / (scale * Fs0), 1.2) << "scale " << scale;
    EXPECT_LT(force[k] / (scale * Fs0), 6.0) << "scale " << scale;
  }
  EXPECT_NEAR(force[1] / force[0], 2.0, 2 * 1e-2);
}

// The tensile stage as a sequence of equilibria (method = "quasistatic", docs/model.md §7), a
// point every 1e-7 in strain (an increment each; the joint's force rises by 0.5 % of F_s per
// point): a single fibre gives EA within 0.5 %, a one-bond lap joint breaks at the bond's shear
// strength within 1 % (the peak is the last balanced point below it: no dynamic overshoot), and
// the six-bond joint's cascade gives the slow dynamic test's strength within 2 % and doubles with
// the bond strength factor within 1 %.
TEST(Stages, QuasistaticTensileGivesEAAndTheJointStrengths) {
  const std::string quasistatic = "method = \"quasistatic\"\n";
  const fs::path fibre = run_dir("fibre_grips_qs");
  run(strip(false, 0, 1) + quasistatic, fibre);
  const double EA = 30e9 * kPi * 1e-10;
  const double E = curve_attribute(fibre / "tensile.h5", "modulus") *
                   curve_attribute(fibre / "tensile.h5", "width") *
                   curve_attribute(fibre / "tensile.h5", "thickness");
  const double Fs0 = 2e-4;
  const auto joint = [&](const std::string& name, double scale, int lap_um, double max_strain) {
    const fs::path dir = run_dir(name);
    run(strip(true, Fs0, scale, lap_um, max_strain, "1e-7") + quasistatic, dir);
    return peak_force(dir / "tensile.h5");
  };
  const double one = joint("joint_qs", 1, 0, 2e-4);
  const double lap = joint("lap_qs1", 1, 100, 2e-3), lap2 = joint("lap_qs2", 2, 100, 2e-3);
  const double dynamic = peak_force(run_joint("lap_dynamic", Fs0, 1, 100, 2e-3));
  std::printf(
      "[ figure   ] quasistatic tension: EA %+.2e; one bond %+.2e of F_s; six bonds %.4f "
      "F_s (dynamic %.4f), factor 2 gives %.4f\n",
      E / EA - 1, one / Fs0 - 1, lap / Fs0, dynamic / Fs0, lap2 / lap);
  EXPECT_NEAR(E / EA, 1.0, 5e-3);
  EXPECT_NEAR(one / Fs0, 1.0, 1e-2);
  EXPECT_NEAR(lap / dynamic, 1.0, 2e-2);
  EXPECT_NEAR(lap2 / lap, 2.0, 2 * 1e-2);
}

// The emboss platen's pattern: the protrusion's gradient matches finite differences, it repeats
// with the pitch, and vanishes between bumps.
TEST(EmbossPattern, ProfileAndGradient) {
  WallPattern p;
  p.kind = WallPattern::Kind::Bumps;
  p.height = 50e-6;
  p.radius = 100e-6;
  p.pitch = 300e-6;
  double hx, hy, ax, ay;
  EXPECT_DOUBLE_EQ(p.protrusion(0, 0, hx, hy), 50e-6);
  EXPECT_DOUBLE_EQ(p.protrusion(300e-6, -600e-6, ax, ay), 50e-6);
  EXPECT_DOUBLE_EQ(p.protrusion(150e-6, 150e-6, ax, ay), 0.0);
  const double x = 40e-6, y = -30e-6, e = 1e-9;
  const double h = p.protrusion(x, y, hx, hy);
  EXPECT_GT(h, 0);
  EXPECT_NEAR(hx, (p.protrusion(x + e, y, ax, ay) - p.protrusion(x - e, y, ax, ay)) / (2 * e),
              1e-6 * std::fabs(hx));
  EXPECT_NEAR(hy, (p.protrusion(x, y + e, ax, ay) - p.protrusion(x, y - e, ax, ay)) / (2 * e),
              1e-6 * std::fabs(hy));
}

// Embossing leaves the network below the bump tips where the bumps are, above it between them.
TEST(Stages, EmbossImprintsThePattern) {
  const fs::path dir = run_dir("emboss");
  run(std::string(kScene) + R"(
[[stages]]
type = "emboss"
duration = "0.2 ms"
target_thickness = "30 um"
speed = "2 m/s"
release = false
pattern = "bumps"
pattern_height = "60 um"
pattern_radius = "100 um"
pattern_pitch = "300 um"
)",
      dir);
  EXPECT_NEAR(curve_attribute(dir / "emboss.h5", "pressed_thickness") / 30e-6, 1.0, 2e-2);
  const System s = checkpoint::load((dir / "emboss.checkpoint.h5").string());
  double under = 0, between = 0;  // highest bead top near a bump centre / far from any
  for (size_t i = 0; i < s.scene().beads.size(); ++i) {
    double hx, hy;
    const double h = s.scene().walls.back().pattern.protrusion(s.scene().beads.x[i].x(),
                                                               s.scene().beads.x[i].y(), hx, hy);
    const double top = s.scene().beads.x[i].z() + s.scene().beads.radius[i];
    if (h > 0.9 * 60e-6) under = std::max(under, top);
    if (h == 0) between = std::max(between, top);
  }
  EXPECT_GT(under, 0) << "no bead lies under a bump";
  EXPECT_LE(under, 30e-6 + 60e-6 * 0.1 + 1e-6);
  EXPECT_GT(between, 30e-6 + 10e-6) << "nothing stands above the tips between the bumps";
}

// ZD compression of a stack of three fibres (2 beads each, touching) between the floor and the
// platen, slowly and heavily damped (the platen stress from the bead–wall forces): the
// platen stress balances the floor's (each summed from its own wall's contacts) within 1 %, and
// the elastic energy of the contacts and walls equals ½ F δ_total of linear springs loaded
// quasi-statically within 2 %.
TEST(Stages, ZdCompressionPlatenAndFloorBalance) {
  const fs::path dir = run_dir("zd_stack");
  run(stack_scene("1 GPa") + R"(
[[stages]]
type = "zd_compression"
duration = "1 ms"
strain_rate = "20 1/s"
max_strain = 0.02
record_strain = 0.002
)",
      dir);
  const fs::path f = dir / "zd_compression.h5";
  const auto stress = curve_column(f, "stress"), floor = curve_column(f, "floor_stress");
  const auto strain = curve_column(f, "strain");
  const auto contact = curve_column(f, "energy_contact"), wall = curve_column(f, "energy_wall");
  ASSERT_GT(stress.size(), 5u);
  const size_t k = stress.size() - 1;
  ASSERT_GT(stress[k], 0.0);
  EXPECT_NEAR(floor[k] / stress[k], 1.0, 1e-2);
  // Springs in series carry one force F: the stored energy is ½ F δ_total, δ_total = strain × h0.
  const double area = 0.2e-3 * 0.2e-3, h0 = 60e-6;
  const double F = stress[k] * area, delta = strain[k] * h0;
  EXPECT_NEAR((contact[k] + wall[k]) / (0.5 * F * delta), 1.0, 2e-2);
}

// A test that goes unstable keeps what it recorded: contacts far too soft for the load (E_t = 1 kPa)
// compressed to 60 % overlap beyond the contact law's bound; the error still reaches the caller,
// and the curve up to it is in zd_compression.h5, marked stopped_by_error.
TEST(Stages, AnUnstableTestKeepsItsCurve) {
  const fs::path dir = run_dir("zd_unstable");
  EXPECT_THROW(run(stack_scene("1 kPa") + R"(
[[stages]]
type = "zd_compression"
duration = "5 ms"
strain_rate = "200 1/s"
max_strain = 0.6
record_strain = 0.01
)",
                   dir),
               Error);
  EXPECT_EQ(curve_attribute(dir / "zd_compression.h5", "stopped_by_error"), 1.0);
  EXPECT_GT(curve_column(dir / "zd_compression.h5", "stress").size(), 3u);
}

// The duration bounds a test stage even when one recorded interval is longer: a platen that
// would need 0.5 ms per recorded strain step stops at the stage's 0.1 ms. Its two points (the
// start and the end) make no stress–density curve: the stage says so with an error, and its
// file keeps them.
TEST(Stages, ZdCompressionStopsAtItsDuration) {
  const fs::path dir = run_dir("zd_duration");
  try {
    run(stack_scene("1 GPa") + R"(
[[stages]]
type = "zd_compression"
duration = "0.1 ms"
strain_rate = "20 1/s"
max_strain = 0.5
record_strain = 0.01
)",
        dir);
    ADD_FAILURE() << "a curve of two points passed for a measured one";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("zd_compression: no stress–density curve: only 2 points"), std::string::npos)
        << what;
  }
  const auto time = curve_column(dir / "zd_compression.h5", "time");
  ASSERT_GE(time.size(), 2u);
  EXPECT_LE(time.back() - time.front(), 0.1e-3 * (1 + 1e-3));  // to the step
  EXPECT_GT(time.back() - time.front(), 0.1e-3 * (1 - 1e-3));
}

namespace {

// The bowed fibre compressed to 40 % of its height (50 µm) by zd_compression with `keys`; its
// material's friction `mu`. The platen stress every 0.02 of strain.
std::vector<double> bowed_compression(const std::string& name, const std::string& mu,
                                      const std::string& keys) {
  std::string scene = kBowedFibre;
  const std::string friction = "friction = 0.3";
  scene.replace(scene.find(friction), friction.size(), "friction = " + mu);
  const fs::path dir = run_dir(name);
  run(scene + R"(
[[stages]]
type = "zd_compression"
duration = "50 ms"
max_strain = 0.4
record_strain = 0.02
)" + keys,
      dir);
  return curve_column(dir / "zd_compression.h5", "stress");
}

// The largest difference between two curves of one scene, relative to the first one's last stress.
double curve_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (size_t k = 0; k < std::min(a.size(), b.size()); ++k)
    d = std::max(d, std::fabs(a[k] - b[k]) / a.back());
  return d;
}

}  // namespace

// The bowed fibre's arch flattened by the platen: its ends slide apart on the floor against
// friction μ = 0.3. A damped dynamic test at 400 /s is quasi-static (at 200 /s its curve moves by
// 1e-5 of the largest stress). The quasistatic sequence of FIRE equilibria converges to it with
// the increment, to first order: FIRE's pseudo-time path loads the tangential springs
// (docs/model.md §7), within 2 % at Δε = 0.005 (0.9 % measured) and 0.5 % at Δε = 0.001 (0.2 %),
// at least twice as close at the smaller increment. Without friction the curve is 8 % softer:
// the agreement rests on the friction history carried through the relaxations.
TEST(Stages, QuasistaticZdCompressionConvergesToTheSlowDynamicCurve) {
  const auto dynamic = bowed_compression("bowed_400", "0.3", "strain_rate = \"400 1/s\"\n");
  const auto slower = bowed_compression("bowed_200", "0.3", "strain_rate = \"200 1/s\"\n");
  const std::string quasistatic = "method = \"quasistatic\"\ntolerance = 1e-5\n";
  const auto coarse = bowed_compression("bowed_qs_coarse", "0.3", quasistatic);
  const auto fine = bowed_compression("bowed_qs_fine", "0.3", quasistatic + "increment = 0.001\n");
  const auto frictionless = bowed_compression("bowed_frictionless", "0", quasistatic);
  for (const auto* curve : {&slower, &coarse, &fine, &frictionless})
    ASSERT_EQ(curve->size(), dynamic.size());
  ASSERT_EQ(dynamic.size(), 21u);
  const double rate = curve_difference(dynamic, slower);
  const double e_coarse = curve_difference(dynamic, coarse),
               e_fine = curve_difference(dynamic, fine);
  const double friction = curve_difference(dynamic, frictionless);
  std::printf(
      "[ figure   ] bowed fibre to 40 %%, of the largest stress %.4g Pa: dynamic 200 vs "
      "400 /s %.2e; quasistatic Δε 0.005 %.2e, 0.001 %.2e; frictionless %.2e\n",
      dynamic.back(), rate, e_coarse, e_fine, friction);
  EXPECT_LT(rate, 1e-4);
  EXPECT_LT(e_coarse, 2e-2);
  EXPECT_LT(e_fine, 5e-3);
  EXPECT_LT(e_fine, 0.5 * e_coarse);
  EXPECT_GT(friction, 5e-2);
}

// A quasistatic test whose steps cannot balance an increment stops with an error that names the
// increment and the bound, and keeps the curve recorded before it (stopped_by_error).
TEST(Stages, QuasistaticZdCompressionStopsWhereItsStepsRunOut) {
  const fs::path dir = run_dir("zd_quasistatic_budget");
  try {
    run(stack_scene("1 GPa") + R"(
[[stages]]
type = "zd_compression"
steps = 20
method = "quasistatic"
max_strain = 0.02
record_strain = 0.002
)",
        dir);
    ADD_FAILURE() << "20 force evaluations balanced every increment";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("zd_compression: the increment to strain 0.002: FIRE relaxation did not "
                        "converge in"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("the stage's duration or steps bound the force evaluations"),
              std::string::npos)
        << what;
  }
  EXPECT_EQ(curve_attribute(dir / "zd_compression.h5", "stopped_by_error"), 1.0);
  EXPECT_EQ(curve_column(dir / "zd_compression.h5", "stress").size(), 1u);
}

// The relax stage brings the cantilever of cases/cantilever (clamped by its first two beads, free
// length L = 0.98 mm) to its static self-weight deflection q L⁴ / (8 E I), q = ρ π a² g, in pseudo-
// time: within 1 % (lumped masses, as Beam.CantileverSelfWeight; the shear term is 3e-4 of it).
// A strong field, g = 1e4 m/s², keeps the deflection well above round-off.
TEST(Stages, RelaxReachesTheStaticCantileverDeflection) {
  const fs::path dir = run_dir("relax");
  run(R"(gravity = [0, 0, "-1e4 m/s^2"]
[domain]
lo = ["-0.1 mm", "-0.1 mm", "-0.2 mm"]
hi = ["1.1 mm", "0.1 mm", "0.1 mm"]
[materials.pulp]
density = "1500 kg/m^3"
youngs_modulus = "30 GPa"
poisson_ratio = 0.3
[[fibres]]
material = "pulp"
radius = "10 um"
points = [[0, 0, 0], ["1 mm", 0, 0]]
fixed_beads = [0, 1]
[contact]
model = "none"
[[stages]]
type = "relax"
steps = 400000
tolerance = 1e-6
)",
      dir);
  const System s = checkpoint::load((dir / "relax.checkpoint.h5").string());
  const double a = 10e-6, L = 0.98e-3, E = 30e9, q = 1500 * kPi * a * a * 1e4;
  const double expected = q * std::pow(L, 4) / (8 * E * kPi * std::pow(a, 4) / 4);
  const double got = -s.scene().beads.x[s.scene().beads.size() - 1].z();
  std::printf("[ figure   ] relax stage: tip deflection %.6e m vs q L^4/8EI %.6e m (error %+.2e)\n",
              got, expected, got / expected - 1);
  EXPECT_NEAR(got / expected, 1.0, 1e-2);
  EXPECT_EQ(s.scene().time, 0.0);                                  // pseudo-time
  EXPECT_EQ(curve_column(dir / "relax.h5", "stress").size(), 0u);  // a stage without a curve
}

// The crepe chain of the tests (tests/cases/crepe_chain.toml): a glued mat creped.
const std::string kCrepeChain = FIBRENET_SOURCE_DIR "/tests/cases/crepe_chain.toml";

std::string crepe_chain() {
  std::ifstream in(kCrepeChain);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The adhere stage's criterion: the gap glues the 78 beads on the floor and none of the fibres on
// top (20 µm up); a fraction glues that share of them at random, the same ones for the same seed.
TEST(Stages, AdhereGluesTheBeadsWithinTheGapOrAFractionOfThem) {
  const auto glued = [](const std::string& keys, const std::string& name) {
    const fs::path dir = run_dir(name);
    // The chain's scene with an adhere stage alone (a base's stages are replaced).
    run("base = \"" + kCrepeChain + "\"\n" +
            "[[stages]]\ntype = \"adhere\"\nsteps = 1\nstiffness = \"1e12 Pa/m\"\n"
            "normal_strength = \"0.1 MPa\"\nshear_strength = \"0.2 MPa\"\n"
            "normal_energy = \"1 N/m\"\nshear_energy = \"2 N/m\"\n" +
            keys,
        dir);
    const hid_t f = H5Fopen((dir / "adhere.checkpoint.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    const hid_t d = H5Dopen2(f, "/adhesives/bead", H5P_DEFAULT);
    const hid_t sp = H5Dget_space(d);
    std::vector<int32_t> beads(static_cast<size_t>(H5Sget_simple_extent_npoints(sp)));
    if (!beads.empty()) H5Dread(d, H5T_NATIVE_INT32, H5S_ALL, H5S_ALL, H5P_DEFAULT, beads.data());
    H5Sclose(sp);
    H5Dclose(d);
    H5Fclose(f);
    return beads;
  };
  EXPECT_EQ(glued("gap = \"1 um\"\n", "adhere_gap").size(), 78u);
  EXPECT_EQ(glued("gap = \"25 um\"\n", "adhere_wide").size(), 78u + 3 * 15);  // and the top
  const auto half = glued("fraction = 0.5\nseed = 4\n", "adhere_half");
  std::printf("[ figure   ] adhere: fraction 0.5 glued %zu of 78\n", half.size());
  EXPECT_GT(half.size(), 78u * 3 / 10);
  EXPECT_LT(half.size(), 78u * 7 / 10);
  EXPECT_EQ(glued("fraction = 0.5\nseed = 4\n", "adhere_half_again"), half);
  EXPECT_NE(glued("fraction = 0.5\nseed = 5\n", "adhere_half_other"), half);
}

// A glued mat creped (the crepe chain: three fibres along MD on the floor, three across on top,
// bonded at the crossings, the bottom ones glued): the sheet moves with
// the surface, so the blade first feels it within one recorded row of the time its front needs to
// close the gap, (gap − top · cot α)/V to gap/V; the sheet pushes the blade downstream; the curve's
// broken-adhesive share is the log's; the crepe stage's figures are recorded.
TEST(Stages, CrepedSheetMeetsTheBladeWhenTheSurfaceBringsIt) {
  const fs::path dir = run_dir("crepe");
  const std::string text = crepe_chain();
  run(text, dir);
  const fs::path crepe = dir / "crepe.h5";
  const double V = curve_attribute(crepe, "machine_speed"), alpha = 85 * kPi / 180;
  const double row = 20e-6 / 400, top = 40e-6, gap = 20e-6;
  const double impact = curve_attribute(crepe, "impact_time");
  std::printf("[ figure   ] crepe: impact after %.4g s, kinematics %.4g to %.4g s\n", impact,
              (gap - top / std::tan(alpha)) / V, gap / V);
  EXPECT_GE(impact, (gap - top / std::tan(alpha)) / V);
  EXPECT_LE(impact, gap / V + row);
  const std::vector<double> fx = curve_column(crepe, "blade_force_x");
  ASSERT_FALSE(fx.empty());
  EXPECT_GT(*std::max_element(fx.begin(), fx.end()), 0);
  const double glued = curve_attribute(crepe, "adhesives_before");
  EXPECT_EQ(glued, 3 * 26);  // the three bottom fibres' beads (0.5 mm at 2a spacing: 26 beads)
  const hid_t f = H5Fopen(crepe.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t d = H5Dopen2(f, "/broken_adhesives/time", H5P_DEFAULT);
  const hid_t sp = H5Dget_space(d);
  const double logged = static_cast<double>(H5Sget_simple_extent_npoints(sp));
  H5Sclose(sp);
  H5Dclose(d);
  H5Fclose(f);
  EXPECT_DOUBLE_EQ(curve_column(crepe, "adhesives_broken").back(), logged / glued);
  EXPECT_TRUE(std::isfinite(curve_attribute(crepe, "crepe_frequency")));
  EXPECT_GE(curve_attribute(crepe, "fragments"), 0);
  // The stage alone at another step, from the adhere checkpoint; past the critical step, refused.
  try {
    run(text + "step_factor = 1000\n", dir, "crepe");
    ADD_FAILURE() << "a crepe step 1000 times the automatic one ran";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("above the critical step"), std::string::npos) << e.what();
  }
  // A rounded tip (10 µm) touching the surface meets the sheet too; one whose arc would reach past
  // the face is refused.
  run(text + "tip_radius = \"10 um\"\n", dir, "crepe");
  EXPECT_TRUE(std::isfinite(curve_attribute(crepe, "impact_time")));
  const std::vector<double> rounded = curve_column(crepe, "blade_force_x");
  ASSERT_FALSE(rounded.empty());
  EXPECT_GT(*std::max_element(rounded.begin(), rounded.end()), 0);
  try {
    run(text + "tip_radius = \"1 mm\"\n", dir, "crepe");
    ADD_FAILURE() << "a 1 mm tip radius on a blade of a fraction of a millimetre ran";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("leaves no blade face"), std::string::npos) << e.what();
  }
  // The generated blade's triangles written to an STL file in the blade's frame, wider in y: the
  // blade of blade_file gives the generated blade's run (impact time equal, the blade force
  // within 1e-9 of its largest); a file narrower than the box and a period each side is refused.
  const std::string height = "blade_height = \"0.2 mm\"\n";
  const auto stl = [&](const char* name, double y0, double y1) {
    const MeshWall m = doctor_blade_mesh({Vec3::Zero(), 85 * kPi / 180, 0.2e-3, 0}, y0, y1, 0);
    const fs::path path = dir / name;
    fibredem::testing::write_ascii_stl(path.string(), m.vertices, m.faces);
    return path.string();
  };
  run(text + height, dir, "crepe");
  const std::vector<double> generated = curve_column(crepe, "blade_force_x");
  const double generated_impact = curve_attribute(crepe, "impact_time");
  run(text + height + "blade_file = \"" + stl("blade.stl", -1e-3, 1.3e-3) + "\"\n", dir, "crepe");
  const std::vector<double> from_file = curve_column(crepe, "blade_force_x");
  ASSERT_EQ(from_file.size(), generated.size());
  const double largest = *std::max_element(generated.begin(), generated.end());
  double difference = 0;
  for (size_t k = 0; k < generated.size(); ++k)
    difference = std::max(difference, std::abs(from_file[k] - generated[k]));
  std::printf(
      "[ figure   ] crepe: blade from STL against the generated one: impact %.4g / %.4g s, "
      "blade force %.2e of its largest\n",
      curve_attribute(crepe, "impact_time"), generated_impact, difference / largest);
  EXPECT_EQ(curve_attribute(crepe, "impact_time"), generated_impact);
  EXPECT_LT(difference, 1e-9 * largest);
  try {
    run(text + height + "blade_file = \"" + stl("narrow.stl", 0, 0.3e-3) + "\"\n", dir, "crepe");
    ADD_FAILURE() << "a blade file narrower than the box and a period each side ran";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("it must span"), std::string::npos) << e.what();
  }
}

// The press as a sequence of equilibria (method = "quasistatic"): the bowed fibre pressed to a
// 25 µm gap and released gives the slow dynamic press's platen pressure at the gap and thickness
// after release, elastic and set, within 1 % (measured 0.02 %). Pressed to a pressure, its last
// balance is within 1 % of the target (kPressureTolerance; measured 0.02 % at 3 kPa, 0.7 % at
// 10 kPa), where the dynamic press's servo passes it (by 7 % at 10 kPa at 0.2 m/s).
TEST(Stages, QuasistaticPressGivesTheSlowPressAndReachesItsTargetPressure) {
  const auto press = [](const std::string& name, const std::string& keys) {
    const fs::path dir = run_dir(name);
    run(std::string(kBowedFibre) + R"(
[[stages]]
type = "press"
duration = "3 ms"
speed = "0.2 m/s"
hold = "50 us"
release_speed = "0.05 m/s"
relax = "0.2 ms"
)" + keys,
        dir);
    return dir / "press.h5";
  };
  const std::string quasistatic = "method = \"quasistatic\"\n";
  for (const std::string set : {"false", "true"}) {
    const std::string keys = "target_thickness = \"25 um\"\nset_shape = " + set + "\n";
    const fs::path dynamic = press("press_dynamic_" + set, keys),
                   qs = press("press_qs_" + set, keys + quasistatic);
    for (const char* figure : {"pressure_at_hold", "thickness_after"})
      EXPECT_NEAR(curve_attribute(qs, figure) / curve_attribute(dynamic, figure), 1.0, 1e-2)
          << figure << ", set_shape = " << set;
    EXPECT_EQ(curve_attribute(qs, "increment"), 2e-3);
  }
  for (const double target : {3e3, 1e4}) {
    const fs::path qs = press(fmt::format("press_qs_{}", target),
                              fmt::format("target_pressure = \"{} Pa\"\n", target) + quasistatic);
    EXPECT_NEAR(curve_attribute(qs, "pressure_at_hold") / target, 1.0, 1e-2) << target << " Pa";
  }
  // The held stack bonded under the platen and released, both presses quasistatic: it keeps the
  // held thickness within 1 %, as the dynamic chain of BondedUnderTheHeldPlatenKeepsThePressedThickness.
  const fs::path dir = held_stack("press_qs_bonded", true, quasistatic);
  const double held = curve_attribute(dir / "press.h5", "thickness_after");
  EXPECT_NEAR(curve_attribute(dir / "press.h5", "pressed_thickness") / 54e-6, 1.0, 1e-9);
  EXPECT_LT(held, 0.95 * 60e-6);
  EXPECT_NEAR(curve_attribute(dir / "release.h5", "pressed_thickness") / 54e-6, 1.0, 1e-9);
  EXPECT_NEAR(curve_attribute(dir / "release.h5", "thickness_after") / held, 1.0, 1e-2);
}
