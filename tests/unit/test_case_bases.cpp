// Case files with a base (docs/case_files.md, "Bases"): the merge rule, chains, paths relative to
// the file that names them, and the errors (file:line of the file that holds the key, the key,
// the reason).
#include "fibredem/case/case_file.hpp"
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>

using namespace fibredem;
namespace fs = std::filesystem;

namespace {

::testing::AssertionResult contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "\"" << text << "\" does not contain \"" << part << "\"";
}

// An 11-bead fibre and two dynamics stages (named dynamics and dynamics_2). Line numbers matter.
const std::string kBase = R"(gravity = [0, 0, "-9.81 m/s^2"]
[domain]
lo = ["-1 mm", "-1 mm", "-1 mm"]
hi = ["1 mm", "1 mm", "1 mm"]
periodic = ["x"]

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

[[stages]]
type = "dynamics"
duration = "2 us"
)";

// A directory of its own for each test, removed at its end.
class CaseBases : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("fibrenet_bases_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "sub");
    write("base.toml", kBase);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string error_of(const std::string& name) const {
    try {
      read_case(path(name));
    } catch (const Error& e) {
      return e.what();
    }
    return "no error";
  }

  fs::path dir_;
};

}  // namespace

// Tables merge key by key, a value or an array replaces, a table given for an array merges into
// the entries it names (by name, the stages' default names included, or by index), `remove`
// deletes from the base first: the result is the case written out in full.
TEST_F(CaseBases, OverridesMergeIntoTheBase) {
  write("sub/case.toml", R"(base = "../base.toml"
remove = ["domain.periodic", "stages.dynamics.duration"]
gravity = [0, 0, 0]

[domain]
hi = ["2 mm", "1 mm", "1 mm"]

[materials.pulp]
transverse_modulus = "3 GPa"

[fibres.0]
radius = "9 um"

[stages.dynamics]
steps = 3

[stages.dynamics_2]
name = "later"
duration = "5 us"
)");
  const std::string full = write("full.toml", R"(gravity = [0, 0, 0]
[domain]
lo = ["-1 mm", "-1 mm", "-1 mm"]
hi = ["2 mm", "1 mm", "1 mm"]

[materials.pulp]
density = "1500 kg/m^3"
youngs_modulus = "30 GPa"
transverse_modulus = "3 GPa"

[[fibres]]
material = "pulp"
radius = "9 um"
points = [[0, 0, 0], ["200 um", 0, 0]]

[contact]
model = "none"

[[stages]]
type = "dynamics"
steps = 3

[[stages]]
type = "dynamics"
name = "later"
duration = "5 us"
)");
  const Case c = read_case(path("sub/case.toml"));
  EXPECT_EQ(c.resolved_toml(), read_case(full).resolved_toml());
  EXPECT_FALSE(c.resolved.contains("base"));
  EXPECT_FALSE(c.resolved.contains("remove"));
  EXPECT_FALSE(c.system.scene().domain.periodic[0]);
  ASSERT_EQ(c.stages.size(), 2u);
  EXPECT_EQ(c.stages[1].name, "later");
  // The base itself is what it says.
  EXPECT_DOUBLE_EQ(read_case(path("base.toml")).system.scene().domain.hi[0], 1e-3);
  // A checkpoint of the extending case is one of the full case (its provenance is the resolved
  // case), and not one of the base.
  std::FILE* progress = std::tmpfile();
  run_case(read_case(path("sub/case.toml")), {path("out"), ""}, progress);
  run_case(read_case(full), {path("out"), "later"}, progress);
  std::fclose(progress);
  try {
    run_case(read_case(path("base.toml")), {path("out"), "dynamics_2"}, stderr);
    ADD_FAILURE() << "the base's case ran from the extending case's checkpoint";
  } catch (const Error& e) {
    EXPECT_TRUE(contains(e.what(), "domain.hi was")) << e.what();
  }
}

// An array of tables given again replaces the whole list; bases chain, each relative to the file
// that names it; removing a stage renames the stages after it as fibrenet names them.
TEST_F(CaseBases, ListsReplaceAndBasesChain) {
  write("sub/one.toml",
        "base = \"../base.toml\"\n\n[[stages]]\ntype = \"dynamics\"\nname = \"only\"\n"
        "steps = 7\n");
  write("two.toml", "base = \"sub/one.toml\"\n\n[stages.only]\nsteps = 8\n");
  const Case c = read_case(path("two.toml"));
  ASSERT_EQ(c.stages.size(), 1u);
  EXPECT_EQ(c.stages[0].name, "only");
  EXPECT_EQ(*c.stages[0].steps, 8);
  write("removed.toml",
        "base = \"base.toml\"\nremove = [\"stages.0\"]\n\n[stages.dynamics]\n"
        "duration = \"4 us\"\n");
  const Case r = read_case(path("removed.toml"));
  ASSERT_EQ(r.stages.size(), 1u);
  EXPECT_EQ(r.stages[0].name, "dynamics");
  EXPECT_DOUBLE_EQ(*r.stages[0].duration, 4e-6);
}

// Errors name the file that holds the key (a base's own keys are checked as the case's), its
// line, the key and the reason.
TEST_F(CaseBases, ErrorsNameTheFileThatHoldsTheKey) {
  const std::string a = path("a.toml"), b = path("b.toml");
  write("a.toml", "base = \"a.toml\"\n");
  EXPECT_TRUE(
      contains(error_of("a.toml"), a + ":1: key 'base': the chain of bases comes back to " + a));
  write("a.toml", "# a\nbase = \"b.toml\"\n");
  write("b.toml", "base = \"a.toml\"\n");
  EXPECT_TRUE(contains(error_of("a.toml"), b + ":1: key 'base': the chain of bases comes back to " +
                                               a + ": " + a + " → " + b + " → " + a));
  write("a.toml", "base = \"sub/none.toml\"\n");
  EXPECT_TRUE(contains(error_of("a.toml"), a + ":1: key 'base': cannot read the base case file " +
                                               path("sub/none.toml")));
  write("a.toml", "base = \"sub\"\n");
  EXPECT_TRUE(contains(error_of("a.toml"), a + ":1: key 'base': cannot read the base case file"));
  write("a.toml", "base = \"/dev/zero\"\n");  // not a file: reading it would never end
  EXPECT_TRUE(
      contains(error_of("a.toml"), a + ":1: key 'base': cannot read the base case file /dev/zero"));
  write("a.toml", "base = 3\n");
  EXPECT_TRUE(contains(error_of("a.toml"), a + ":1: key 'base': expected a string"));
  write("a.toml", "base = \"base.toml\"\n[domain]\nhii = 1\n");
  EXPECT_TRUE(
      contains(error_of("a.toml"), a + ":3: key 'domain.hii': unknown key (did you mean 'hi'?)"));
  std::string bad = kBase;
  bad.replace(bad.find("model"), 5, "modle");
  write("base.toml", bad);
  write("a.toml", "base = \"base.toml\"\n[contact]\nfriction = true\n");
  EXPECT_TRUE(
      contains(error_of("a.toml"), path("base.toml") + ":17: key 'contact.modle': unknown key"));
  write("base.toml", kBase);
  write("a.toml", "base = \"base.toml\"\n[fibres.0]\nradius = \"9 GPa\"\n");
  EXPECT_TRUE(contains(error_of("a.toml"), a + ":3: key 'fibres.radius': expected a length"));
  write("a.toml", "base = \"base.toml\"\n\n[stages.press]\nsteps = 1\n");
  EXPECT_TRUE(
      contains(error_of("a.toml"),
               a + ":3: key 'stages.press': the base's stages has no entry 'press' (an index "
                   "or a name); its entries: 0 (dynamics), 1 (dynamics_2)"));
  write("a.toml", "base = \"base.toml\"\n[stages.2]\nsteps = 1\n");
  EXPECT_TRUE(
      contains(error_of("a.toml"), a + ":2: key 'stages.2': the base's stages has no entry '2'"));
  write("a.toml", "base = \"base.toml\"\nremove = [\"stages.dynamics.steps\"]\n");
  EXPECT_TRUE(contains(error_of("a.toml"),
                       a + ":2: key 'remove': \"stages.dynamics.steps\" names nothing in the base: "
                           "stages.dynamics has no 'steps'"));
  write("a.toml", "base = \"base.toml\"\nremove = [\"gravity.x\"]\n");
  EXPECT_TRUE(contains(error_of("a.toml"), a + ":2: key 'remove': \"gravity.x\" names nothing in "
                                               "the base: gravity has no 'x'"));
  write("a.toml", "base = \"base.toml\"\nremove = \"gravity\"\n");
  EXPECT_TRUE(
      contains(error_of("a.toml"), a + ":2: key 'remove': expected a list of dotted paths"));
  write("a.toml", "remove = [\"gravity\"]\n" + kBase);
  EXPECT_TRUE(contains(error_of("a.toml"), a + ":1: key 'remove': removes keys of a base"));
  write("a.toml", "base = \"base.toml\"\n[stages.0]\nname = \"x y\"\n");
  EXPECT_TRUE(contains(error_of("a.toml"), a + ":3: key 'stages.name': \"x y\" must be letters"));
}
