// The registration points of the extensible families (docs/extending.md): a case key's choices,
// its reference text and the value read come from one list; every registered contact law reads
// back and gets its kernels; the sphere drag laws are one list; stages print through the run;
// fibrecfd's refusals reach the caller as an Error.
#include "fibredem/case/case_file.hpp"
#include "fibrecfd/sphere_drag.hpp"
#include <filesystem>
#include <fstream>
#include <fmt/format.h>
#include <gtest/gtest.h>

using namespace fibredem;

namespace {

::testing::AssertionResult contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "\"" << text << "\" does not contain \"" << part << "\"";
}

// Two glass spheres 0.99 mm apart (radius 0.5 mm: they touch), with the given [contact] lines
// and stages, at a given dt (a scene without contacts has no critical step).
std::string two_spheres(const std::string& contact, const std::string& stages) {
  return fmt::format(R"([domain]
lo = ["-2 mm", "-2 mm", "-2 mm"]
hi = ["2 mm", "2 mm", "2 mm"]

[materials.glass]
density = "2500 kg/m^3"
youngs_modulus = "63 GPa"
friction = 0.3

[[spheres]]
material = "glass"
radius = "0.5 mm"
positions = [[0, 0, 0], ["0.99 mm", 0, 0]]

[integration]
dt = "1 ns"

[contact]
{}

{})",
                     contact, stages);
}

const std::string kOneStep = "[[stages]]\ntype = \"dynamics\"\nsteps = 1\n";

}  // namespace

TEST(Registry, ContactKeysListTheRegisteredLaws) {
  const TableSchema& contact = case_table("contact");
  EXPECT_EQ(contact.find("model")->choices, names_of(normal_laws()));
  EXPECT_EQ(contact.find("tangential")->choices, names_of(tangential_laws()));
  EXPECT_EQ(contact.find("model")->fallback, "\"" + normal_laws().front().name + "\"");
  for (const auto& law : normal_laws())
    EXPECT_TRUE(contains(contact.find("model")->meaning, law.meaning));
}

// Each pair of registered laws is read from its name, and the kernels chosen at set-up are its.
TEST(Registry, EveryRegisteredContactLawSelectsItsKernels) {
  for (const auto& normal : normal_laws())
    for (const auto& tangential : tangential_laws()) {
      Case c = parse_case(two_spheres(fmt::format("model = \"{}\"\ntangential = \"{}\"",
                                                  normal.name, tangential.name),
                                      kOneStep),
                          "case.toml");
      EXPECT_EQ(c.system.contact().normal, normal.value);
      EXPECT_EQ(c.system.contact().tangential, tangential.value);
      c.set_up();
      const std::string kernels = c.system.kernel_description();
      if (normal.value == NormalLaw::None) {
        EXPECT_TRUE(contains(kernels, "no contacts"));
        continue;
      }
      std::string tag;
      detail::visit_law(TangentialLaws{}, tangential.value, [&](auto law) { tag = law.tag; });
      EXPECT_TRUE(contains(kernels, normal.name + "/" + tag))
          << normal.name << " " << tangential.name;
      c.system.step_once();
      EXPECT_LT(c.system.scene().beads.f[0].x(), 0) << normal.name << ": the touching pair repels";
    }
}

TEST(Registry, ChoiceReturnsTheEntryAndListsTheNamesOfTheOthers) {
  const std::vector<Option<int>> family = {{"first", "the default", 1}, {"second", "", 2}};
  const TableSchema schema{"t", "[t]", "a table", {choice_key("pick", family, "which one")}};
  EXPECT_EQ(schema.keys[0].meaning, "which one: first (the default), second");
  EXPECT_EQ(schema.keys[0].fallback, "\"first\"");
  const toml::table given = toml::parse("pick = \"second\"");
  Section s(given, schema, "t");
  EXPECT_EQ(s.choice("pick", family).value, 2);
  const toml::table none;
  Section defaulted(none, schema, "t");
  EXPECT_EQ(defaulted.choice("pick", family).value, 1);
  const toml::table wrong = toml::parse("pick = \"secnd\"");
  Section w(wrong, schema, "t");
  try {
    w.choice("pick", family);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_TRUE(
        contains(e.what(), "(did you mean \"second\"?); valid values: \"first\", \"second\""));
  }
}

// One list: names, dispatch and the dense flag (a law of the void fraction) agree.
TEST(Registry, SphereDragLawsAreOneList) {
  const fibrecfd::Vec3 w(0.01, 0, 0);
  for (const fibrecfd::SphereDragEntry& e : fibrecfd::sphere_drag_laws()) {
    EXPECT_EQ(fibrecfd::sphere_drag_law_from_name(e.name), e.law);
    EXPECT_EQ(fibrecfd::name(e.law), e.name);
    EXPECT_EQ(fibrecfd::sphere_drag(e.law, 1e-4, w, 1000, 1e-3, 0.6).force,
              e.drag(1e-4, w, 1000, 1e-3, 0.6).force);
    const double dilute = e.drag(1e-4, w, 1000, 1e-3, 1.0).beta;
    const double dense = e.drag(1e-4, w, 1000, 1e-3, 0.6).beta;
    EXPECT_EQ(e.dense, dense != dilute) << e.name;
  }
  const Parameter& key = *stage_schema(*std::find_if(stage_types().begin(), stage_types().end(),
                                                     [](const StageType& t) {
    return t.name == "deposit";
                          })).find("sphere_drag");
  EXPECT_EQ(key.choices, names_of(fibrecfd::sphere_drag_laws()));
}

// A stage's own line goes to the run's progress stream, named by the stage.
TEST(Registry, StagesPrintThroughTheRun) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "fibrenet_test_registry_log";
  fs::remove_all(dir);
  std::string text = two_spheres("model = \"hertz\"", kOneStep);
  // A fibre for the bond stage to look at (its beads far from the spheres).
  text.insert(text.find("[contact]"), R"([[fibres]]
material = "glass"
radius = "0.1 mm"
points = [[0, "1 mm", 0], ["1 mm", "1 mm", 0]]

)");
  text += "[[stages]]\ntype = \"bond\"\nname = \"glue\"\nsteps = 1\nyoungs_modulus = \"1 GPa\"\n";
  std::FILE* progress = std::tmpfile();
  run_case(parse_case(text, "case.toml"), {dir.string(), ""}, progress);
  std::rewind(progress);
  std::string all;
  char line[512];
  while (std::fgets(line, sizeof line, progress)) all += line;
  std::fclose(progress);
  // The two touching spheres are the one candidate (each sphere is a fibre of one bead).
  EXPECT_TRUE(contains(all,
                       "fibrenet: glue: 1 fibre–fibre bonds from 1 candidate contacts, "
                       "taking over "))
      << all;
  fs::remove_all(dir);
}

// A sphere law refuses a fluid density of 0 (std::invalid_argument in fibrecfd): the deposit
// stage reports it as an Error.
TEST(Registry, FibrecfdRefusalsBecomeErrors) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "fibrenet_test_registry_fibrecfd";
  fs::remove_all(dir);
  const std::string text =
      two_spheres("model = \"hertz\"",
                  "[[stages]]\ntype = \"deposit\"\nsteps = 2\nfluid_density = 0\n");
  try {
    run_case(parse_case(text, "case.toml"), {dir.string(), ""}, std::tmpfile());
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_TRUE(contains(e.what(), "deposit: the fluid coupling refused its input: "));
    EXPECT_TRUE(contains(e.what(), "density must be > 0"));
  }
  fs::remove_all(dir);
}

// docs/parameters.md is what the declarations generate (fibrenet params --markdown).
TEST(Registry, ParametersReferenceIsCurrent) {
  std::ifstream in(std::string(FIBRENET_SOURCE_DIR) + "/docs/parameters.md");
  ASSERT_TRUE(in) << "docs/parameters.md";
  const std::string written((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(written, parameter_reference(true))
      << "regenerate: build/dem/fibrenet params --markdown > docs/parameters.md";
}
