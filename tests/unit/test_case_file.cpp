// Case files → System (dem/include/fibredem/case/case_file.hpp): the mapping, defaults, the resolved
// case, and the messages of bad cases (file:line, key, reason).
#include "fibredem/case/case_file.hpp"
#include "fibredem/io/output.hpp"
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>

using namespace fibredem;

namespace {

::testing::AssertionResult contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "\"" << text << "\" does not contain \"" << part << "\"";
}

// A straight fibre of 200 µm, radius 10 µm: 11 beads 20 µm apart. Line numbers matter below.
const std::string kMinimal = R"(gravity = [0, 0, "-9.81 m/s^2"]
[domain]
lo = ["-1 mm", "-1 mm", "-1 mm"]
hi = ["1 mm", "1 mm", "1 mm"]

[materials.pulp]
density = "1500 kg/m^3"
youngs_modulus = "30 GPa"

[[fibres]]
material = "pulp"
radius = "10 um"
points = [[0, 0, 0], ["200 um", 0, 0]]

[contact]
model = "none"

[[stages]]
type = "dynamics"
duration = "1 us"
)";

// kMinimal with the first line containing `from` replaced by `to`.
std::string edited(const std::string& from, const std::string& to) {
  std::string s = kMinimal;
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

std::string error_of(const std::string& text) {
  try {
    parse_case(text, "case.toml");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

std::string error_of_file(const std::string& path) {
  try {
    read_case(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(CaseFile, MinimalCaseBuildsTheSystem) {
  Case c = parse_case(kMinimal, "case.toml");
  const System& s = c.system;
  ASSERT_EQ(s.scene().beads.size(), 11u);
  EXPECT_EQ(s.scene().bonds.size(), 10u);
  ASSERT_EQ(s.scene().materials.size(), 1u);
  EXPECT_DOUBLE_EQ(s.scene().materials[0].youngs_modulus, 30e9);
  EXPECT_DOUBLE_EQ(s.scene().materials[0].shear_modulus, 30e9 / 2.6);  // E / 2(1 + ν), ν = 0.3
  EXPECT_DOUBLE_EQ(s.scene().materials[0].transverse_modulus, 30e9);
  const double a = 10e-6, l = 20e-6, A = kPi * a * a;
  for (size_t k = 0; k < s.scene().bonds.size(); ++k)
    EXPECT_NEAR(s.scene().bonds.length0[k], l, 1e-15);
  EXPECT_NEAR(s.scene().bond_types[s.scene().bonds.type[0]].kn, 30e9 * A / l,
              1e-9 * 30e9 * A / l);                           // EA/ℓ
  EXPECT_NEAR(s.scene().beads.mass[5], 1500 * A * l, 1e-25);  // ρπa²ℓ
  EXPECT_NEAR(s.scene().beads.mass[0], 1500 * A * l / 2, 1e-25);
  EXPECT_NEAR(s.scene().mass_total(), 1500 * A * 200e-6, 1e-24);
  EXPECT_DOUBLE_EQ(s.scene().gravity[2], -9.81);
  EXPECT_DOUBLE_EQ(s.scene().domain.hi[0], 1e-3);
  EXPECT_EQ(s.contact().normal, NormalLaw::None);
  ASSERT_EQ(c.stages.size(), 1u);
  EXPECT_EQ(c.stages[0].name, "dynamics");
  EXPECT_EQ(c.stages[0].steps_at(1e-7), 10);
}

TEST(CaseFile, ResolvedCaseHasEveryDefaultAndReadsBack) {
  const Case c = parse_case(kMinimal, "case.toml");
  const toml::table& r = c.resolved;
  EXPECT_DOUBLE_EQ(*r["materials"]["pulp"]["shear_modulus"].value<double>(), 30e9 / 2.6);
  EXPECT_DOUBLE_EQ(*r["materials"]["pulp"]["restitution"].value<double>(), Material{}.restitution);
  EXPECT_EQ(*r["integration"]["dt"].value<std::string>(), "auto");
  EXPECT_EQ(*r["integration"]["scheme"].value<std::string>(), "symplectic_euler");
  EXPECT_DOUBLE_EQ(*r["fibres"][0]["radius"].value<double>(), 10e-6);
  EXPECT_DOUBLE_EQ(*r["fibres"][0]["bead_spacing"].value<double>(), 20e-6);
  EXPECT_EQ(*r["stages"][0]["name"].value<std::string>(), "dynamics");
  const Case again = parse_case(c.resolved_toml(), "resolved.toml");
  EXPECT_EQ(again.system.scene().beads.size(), c.system.scene().beads.size());
  EXPECT_EQ(again.resolved_toml(), c.resolved_toml());
}

// [parallel]: the decomposition read, keys of the other balancing refused, an imbalance below 1.
TEST(CaseFile, ParallelKeysChooseTheDecomposition) {
  const std::string rcb = kMinimal + "[parallel]\nbalance = \"rcb\"\nweights = \"time\"\n";
  const Case c = parse_case(rcb, "case.toml");
  EXPECT_EQ(c.decomposition.balance, Decomposition::Balance::Rcb);
  EXPECT_EQ(c.decomposition.weights, Decomposition::Weights::Time);
  EXPECT_DOUBLE_EQ(c.decomposition.imbalance, 1.1);
  EXPECT_EQ(parse_case(kMinimal + "[parallel]\nbricks_y = 2\n", "case.toml").decomposition.bricks_y,
            2);
  EXPECT_EQ(error_of(kMinimal + "[parallel]\nweights = \"time\"\n"),
            "case.toml:22: key 'parallel.weights': is for balance = \"rcb\" (the brick grid cuts "
            "the box evenly)");
  EXPECT_EQ(error_of(kMinimal + "[parallel]\nbalance = \"rcb\"\nbricks_x = 2\n"),
            "case.toml:23: key 'parallel.bricks_x': is for balance = \"bricks\" (RCB makes its "
            "own cuts)");
  EXPECT_EQ(error_of(kMinimal + "[parallel]\nbalance = \"rcb\"\nimbalance = 0.9\n"),
            "case.toml:23: key 'parallel.imbalance': the largest part is at least the mean: give "
            "≥ 1");
}

TEST(CaseFile, PolylinesKeepTheirCurl) {
  std::vector<Vec3> arc;
  for (int k = 0; k <= 6; ++k)
    arc.emplace_back(std::cos(kPi / 12 * k) * 1e-3, std::sin(kPi / 12 * k) * 1e-3, 0);
  const std::vector<Vec3> beads = resample_polyline(arc, 40e-6);
  EXPECT_TRUE(beads.front().isApprox(arc.front()));
  EXPECT_TRUE(beads.back().isApprox(arc.back()));
  for (size_t k = 0; k + 1 < beads.size(); ++k)
    EXPECT_LE((beads[k + 1] - beads[k]).norm(), 40e-6 * (1 + 1e-12));
  for (const Vec3& x : beads) {  // on the polyline: between its chords and their circle
    EXPECT_GE(x.norm(), 1e-3 * std::cos(kPi / 24) * (1 - 1e-12));
    EXPECT_LE(x.norm(), 1e-3 * (1 + 1e-12));
  }
}

TEST(CaseFile, FixedBeadsVelocitiesAndSpheres) {
  const std::string text = edited("points = [[0, 0, 0], [\"200 um\", 0, 0]]",
                                  "points = [[0, 0, 0], [\"200 um\", 0, 0]]\n"
                                  "fixed_beads = [0, -1]\nvelocity = [\"1 mm/s\", 0, 0]\n"
                                  "[[spheres]]\nmaterial = \"pulp\"\nradius = \"50 um\"\n"
                                  "positions = [[0, 0, \"0.5 mm\"], [0, 0, \"0.7 mm\"]]");
  const System s = parse_case(text, "case.toml").system;
  ASSERT_EQ(s.scene().beads.size(), 13u);
  EXPECT_EQ(s.scene().beads.inv_mass[0], 0);
  EXPECT_EQ(s.scene().beads.inv_mass[10], 0);
  EXPECT_GT(s.scene().beads.inv_mass[5], 0);
  EXPECT_DOUBLE_EQ(s.scene().beads.v[3][0], 1e-3);
  EXPECT_DOUBLE_EQ(s.scene().beads.radius[12], 50e-6);
  EXPECT_NEAR(s.scene().beads.mass[12], 1500 * 4.0 / 3 * kPi * std::pow(50e-6, 3), 1e-20);
}

TEST(CaseFile, WrongUnitsNameFileLineKeyAndDimensions) {
  EXPECT_EQ(error_of(edited("radius = \"10 um\"", "radius = \"2 GPa\"")),
            "case.toml:12: key 'fibres.radius': expected a length (m), got \"2 GPa\" (a pressure)");
  EXPECT_TRUE(contains(error_of(edited("\"-9.81 m/s^2\"", "\"-9.81 m/s\"")),
                       "case.toml:1: key 'gravity': expected an acceleration (m/s^2), got "
                       "\"-9.81 m/s\" (a velocity)"));
  EXPECT_TRUE(contains(error_of(edited("\"30 GPa\"", "\"3..2 GPa\"")),
                       "case.toml:8: key 'materials.pulp.youngs_modulus': bad number \"3..2\""));
  EXPECT_TRUE(contains(error_of(edited("\"1 us\"", "\"3 furlongs\"")),
                       "case.toml:20: key 'stages.duration': unknown unit \"furlongs\""));
  EXPECT_TRUE(contains(error_of(edited("density = \"1500 kg/m^3\"", "density = -3")),
                       "case.toml:7: key 'materials.pulp.density': must be > 0"));
}

TEST(CaseFile, UnknownKeySuggestsTheNearestAndListsTheValidOnes) {
  const std::string e = error_of(edited("radius =", "raduis ="));
  EXPECT_TRUE(
      contains(e, "case.toml:12: key 'fibres.raduis': unknown key (did you mean 'radius'?)"));
  EXPECT_TRUE(contains(e, "valid keys of [[fibres]]: material, radius, points, beads"));
  EXPECT_TRUE(contains(error_of(edited("[domain]", "[domian]")),
                       "key 'domian': unknown key (did you mean 'domain'?)"));
  EXPECT_TRUE(contains(error_of(edited("material = \"pulp\"", "material = \"pulpp\"")),
                       "case.toml:11: key 'fibres.material': unknown value \"pulpp\" (did you "
                       "mean \"pulp\"?); valid values: \"pulp\""));
}

TEST(CaseFile, MissingRequiredKey) {
  EXPECT_TRUE(contains(error_of(edited("radius = \"10 um\"\n", "")),
                       "case.toml:10: key 'fibres.radius': missing required key (fibre radius a)"));
  EXPECT_TRUE(contains(error_of(edited("duration = \"1 us\"", "")),
                       "key 'stages.duration': give either duration (a time) or steps"));
  EXPECT_TRUE(contains(error_of(edited("points = [[0, 0, 0], [\"200 um\", 0, 0]]", "")),
                       "key 'fibres.points': give either points (a polyline) or beads"));
}

TEST(CaseFile, BeadSpacingAboveTwoRadii) {
  EXPECT_TRUE(contains(
      error_of(edited("radius = \"10 um\"", "radius = \"10 um\"\nbead_spacing = \"30 um\"")),
      "case.toml:13: key 'fibres.bead_spacing': 30 µm is more than 2 radius = 20 µm"));
  EXPECT_TRUE(contains(error_of(edited("points = [[0, 0, 0], [\"200 um\", 0, 0]]",
                                       "beads = [[0, 0, 0], [\"25 um\", 0, 0]]")),
                       "case.toml:13: key 'fibres.beads': beads 0 and 1 are 25 µm apart"));
}

TEST(CaseFile, EmptyDomain) {
  EXPECT_TRUE(contains(error_of(edited("hi = [\"1 mm\", \"1 mm\", \"1 mm\"]",
                                       "hi = [\"1 mm\", \"1 mm\", \"-1 mm\"]")),
                       "case.toml:4: key 'domain.hi': the domain is empty in z"));
}

TEST(CaseFile, UnknownStageTypeAndContactModelListTheValidOnes) {
  EXPECT_TRUE(contains(error_of(edited("type = \"dynamics\"", "type = \"dynamic\"")),
                       "case.toml:19: key 'stages.type': unknown value \"dynamic\" (did you mean "
                       "\"dynamics\"?); valid values: \"generate\", \"dynamics\", \"relax\", "
                       "\"deposit\""));
  EXPECT_TRUE(contains(error_of(edited("model = \"none\"", "model = \"hooke\"")),
                       "case.toml:16: key 'contact.model': unknown value \"hooke\"; valid values: "
                       "\"hertz\", \"linear\", \"none\""));
}

TEST(CaseFile, TomlSyntaxError) {
  EXPECT_TRUE(contains(error_of(edited("radius = \"10 um\"", "radius = = 3")),
                       "case.toml:12: TOML syntax error"));
}

TEST(CaseFile, ReadsARealFileAndNamesIt) {
  const auto dir = std::filesystem::temp_directory_path() / "fibrenet_test_case_file";
  std::filesystem::create_directories(dir);
  const std::string good = (dir / "good.toml").string(), bad = (dir / "bad.toml").string();
  std::ofstream(good) << kMinimal;
  std::ofstream(bad) << edited("radius = \"10 um\"", "radius = \"10 s\"");
  EXPECT_EQ(read_case(good).system.scene().beads.size(), 11u);
  EXPECT_TRUE(
      contains(error_of_file(bad), bad + ":12: key 'fibres.radius': expected a length (m)"));
  EXPECT_TRUE(contains(error_of_file((dir / "missing.toml").string()), "cannot read"));
  std::filesystem::remove_all(dir);
}

// [[meshes]]: the STL file relative to the case, scaled by `unit`, moved by `offset`, about its
// mean unless a centre is given; a bad STL is an error naming the case's key and the STL's facet.
TEST(CaseFile, MeshWallFromAnStlFileBesideTheCase) {
  const auto dir = std::filesystem::temp_directory_path() / "fibrenet_test_case_mesh";
  std::filesystem::create_directories(dir / "parts");
  std::ofstream(dir / "parts" / "plate.stl")
      << "solid plate\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 2 0 0\n"
         "   vertex 2 2 0\n  endloop\n endfacet\n facet normal 0 0 1\n  outer loop\n"
         "   vertex 0 0 0\n   vertex 2 2 0\n   vertex 0 2 0\n  endloop\n endfacet\nendsolid\n";
  std::ofstream(dir / "parts" / "line.stl")
      << "solid line\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n"
         "   vertex 2 0 0\n  endloop\n endfacet\nendsolid\n";
  const std::string mesh =
      "[[meshes]]\nname = \"plate\"\nfile = \"parts/plate.stl\"\nunit = \"0.5 mm\"\n"
      "offset = [\"-0.5 mm\", \"-0.5 mm\", \"-30 um\"]\nangular_velocity = [0, 0, \"2 rad/s\"]\n"
      "material = \"pulp\"\n\n[contact]\nmodel = \"hertz\"";
  const std::string path = (dir / "case.toml").string();
  std::ofstream(path) << edited("[contact]\nmodel = \"none\"", mesh);
  const Case c = read_case(path);
  ASSERT_EQ(c.system.scene().meshes.size(), 1u);
  const MeshWall& m = c.system.scene().meshes[0];
  EXPECT_EQ(m.name, "plate");
  EXPECT_EQ(m.faces.size(), 2u);
  EXPECT_EQ(m.vertices.size(), 4u);
  EXPECT_TRUE(m.centre.isApprox(Vec3(0, 0, -30e-6), 1e-12));
  EXPECT_TRUE(m.to_world(m.vertices[2]).isApprox(Vec3(0.5e-3, 0.5e-3, -30e-6), 1e-12));
  EXPECT_EQ(m.angular_velocity, Vec3(0, 0, 2));
  EXPECT_TRUE(contains(c.resolved_toml(), "centre"));

  std::ofstream(path) << edited("[contact]\nmodel = \"none\"",
                                mesh.substr(0, mesh.find("plate.stl")) + "line.stl" +
                                    mesh.substr(mesh.find("plate.stl") + 9));
  EXPECT_TRUE(contains(error_of_file(path), "key 'meshes.file'"));
  EXPECT_TRUE(contains(error_of_file(path), "line.stl: facet 1 has zero area"));
  std::filesystem::remove_all(dir);
}

TEST(CaseFile, TimeStepAboveTheCriticalStepNamesTheCase) {
  Case c =
      parse_case(edited("[contact]", "[integration]\ndt = \"1 ms\"\n\n[contact]"), "case.toml");
  try {
    c.set_up();
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_TRUE(contains(e.what(),
                         "case.toml: setting up the scene: time step 0.001 s exceeds the "
                         "critical step"));
  }
}

TEST(CaseFile, RunWritesEveryStageAndRestartsFromTheCheckpoint) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "fibrenet_test_run";
  fs::remove_all(dir);
  const std::string text =
      edited("duration = \"1 us\"", "steps = 10\n[[stages]]\ntype = \"dynamics\"\nsteps = 5");
  std::FILE* progress = std::tmpfile();
  run_case(parse_case(text, "case.toml"), {dir.string(), ""}, progress);
  for (const char* f : {"resolved.toml", "dynamics.h5", "dynamics.checkpoint.h5", "dynamics_2.h5",
                        "dynamics_2.checkpoint.h5"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  const System end = checkpoint::load((dir / "dynamics_2.checkpoint.h5").string());
  EXPECT_EQ(end.scene().step, 15);
  run_case(parse_case(text, "case.toml"), {dir.string(), "dynamics_2"}, progress);
  const System again = checkpoint::load((dir / "dynamics_2.checkpoint.h5").string());
  EXPECT_EQ(again.scene().step, 15);
  EXPECT_EQ(again.scene().beads.x, end.scene().beads.x);  // the restart continues bit for bit
  std::rewind(progress);
  char line[512] = {};
  ASSERT_NE(std::fgets(line, sizeof line, progress), nullptr);
  EXPECT_TRUE(contains(line, "fibrenet: dynamics step 10 (100%)"));
  std::fclose(progress);
  fs::remove(dir / "dynamics.checkpoint.h5");
  try {
    run_case(parse_case(text, "case.toml"), {dir.string(), "dynamics_2"}, stderr);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_TRUE(contains(e.what(), "--from dynamics_2: the checkpoint " +
                                       (dir / "dynamics.checkpoint.h5").string() +
                                       " of the previous "
                                       "stage \"dynamics\" does not exist"));
  }
  fs::remove_all(dir);
}

// Every shipped case, and the DEM case of every OpenFOAM case, parses, builds and sets up (the
// automatic step is accepted); those that extend another case (docs/case_files.md, "Bases") say
// base = on their first key line.
TEST(CaseFile, ShippedCasesAreValid) {
  namespace fs = std::filesystem;
  int cases = 0, extended = 0;
  for (const auto& entry : fs::directory_iterator(std::string(FIBRENET_SOURCE_DIR) + "/cases"))
    for (const char* name : {"case.toml", "dem.toml"}) {
      const fs::path file = entry.path() / name;
      if (!fs::exists(file)) continue;
      ++cases;
      Case c = read_case(file.string());
      c.set_up();
      EXPECT_GT(c.system.scene().beads.size(), 0u) << file;
      EXPECT_FALSE(c.stages.empty()) << file;
      EXPECT_FALSE(c.resolved.contains("base")) << file;
      std::ifstream in(file);
      for (std::string line; std::getline(in, line);)
        if (!line.empty() && line[0] != '#') {
          extended += line.rfind("base = ", 0) == 0;
          break;
        }
    }
  EXPECT_GE(cases, 11);
  EXPECT_GE(extended, 5);
}

TEST(CaseFile, ParameterReferenceListsEveryDeclaredKey) {
  const std::string md = parameter_reference(true);
  for (const TableSchema& t : case_schema())
    for (const Parameter& p : t.keys) EXPECT_TRUE(contains(md, "| `" + p.key + "` |"));
  EXPECT_TRUE(contains(md, "| `youngs_modulus` | number | Pa | 30 GPa |"));
}
