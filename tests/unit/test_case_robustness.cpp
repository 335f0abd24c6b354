// Malformed case files (docs/stability.md, "Fuzzing"): any input parses, or is
// a fibredem::Error naming the file (and the key, where one is at fault); never
// a crash or another exception. Inputs: the fuzz corpus (tests/fuzz/corpus),
// the shipped cases as they are, truncated and with bytes overwritten, and
// hand-made malformed cases.
#include "fibredem/case/case_file.hpp"
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <random>
#include <sstream>
#include <sys/wait.h>

using namespace fibredem;
namespace fs = std::filesystem;

namespace {

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// "" when `text` parses (and its resolved case writes back), else the Error's
// message, which must start with the file's name (or with `base_dir`, the
// directory of the files it extends). Any other exception escapes and fails the
// test.
std::string outcome(const std::string& text, const std::string& name,
                    const std::string& base_dir = "") {
  try {
    parse_case(text, name).resolved_toml();
    return "";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_TRUE(what.rfind(name + ":", 0) == 0 ||
                (!base_dir.empty() && what.rfind(base_dir, 0) == 0))
        << "the message does not start with the file: " << what;
    return what;
  }
}

std::vector<fs::path> files_in(const fs::path& dir) {
  std::vector<fs::path> v;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) v.push_back(e.path());
  std::sort(v.begin(), v.end());
  return v;
}

// The case files of cases/ and the DEM case files of its OpenFOAM cases.
std::vector<fs::path> shipped_cases() {
  std::vector<fs::path> v;
  for (const auto& e : fs::directory_iterator(fs::path(FIBRENET_SOURCE_DIR) / "cases"))
    for (const char* name : {"case.toml", "dem.toml"})
      if (fs::exists(e.path() / name)) v.push_back(e.path() / name);
  std::sort(v.begin(), v.end());
  return v;
}

// The shipped cantilever (a 1 mm fibre of 51 beads, one dynamics stage); the
// edits below break one key each.
std::string valid_case() {
  return read_file(fs::path(FIBRENET_SOURCE_DIR) / "cases/cantilever/case.toml");
}

std::string replaced(const std::string& from, const std::string& to) {
  std::string s = valid_case();
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? s : s.replace(at, from.size(), to);
}

std::string repeated(const std::string& s, int n) {
  std::string out;
  for (int k = 0; k < n; ++k) out += s;
  return out;
}

}  // namespace

// The corpus holds copies of the shipped cases (seeds for the fuzzer) and the
// inputs that reached new code; the shipped cases as they are now are fed
// below.
TEST(CaseRobustness, FuzzCorpusParsesOrIsAnError) {
  const std::vector<fs::path> corpus =
      files_in(fs::path(FIBRENET_SOURCE_DIR) / "tests/fuzz/corpus");
  ASSERT_GE(corpus.size(), 20u);
  int parsed = 0;
  for (const fs::path& p : corpus) {
    SCOPED_TRACE(p.string());
    parsed += outcome(read_file(p), p.filename().string()).empty();
  }
  EXPECT_GT(parsed, 0) << "no corpus file parses: the corpus lost its valid cases";
}

TEST(CaseRobustness, TruncatedAndOverwrittenShippedCases) {
  std::mt19937 rng(6);
  for (const fs::path& p : shipped_cases()) {
    SCOPED_TRACE(p.string());
    // Named by its path: a case that extends another finds its base beside it.
    const std::string text = read_file(p), name = p.string(),
                      cases = (fs::path(FIBRENET_SOURCE_DIR) / "cases/").string();
    ASSERT_EQ(outcome(text, name), "");
    for (size_t n = 0; n < text.size(); n += 5) outcome(text.substr(0, n), name, cases);
    for (int k = 0; k < 400; ++k) {  // one byte overwritten by a random one
      std::string t = text;
      t[rng() % t.size()] = static_cast<char>(rng());
      outcome(t, name, cases);
    }
  }
}

TEST(CaseRobustness, BinaryJunk) {
  std::mt19937 rng(7);
  for (size_t size : {1, 7, 64, 4096}) {
    std::string junk;
    for (size_t k = 0; k < size; ++k) junk.push_back(static_cast<char>(rng()));
    EXPECT_NE(outcome(junk, "junk.toml"), "");
  }
  EXPECT_NE(outcome(std::string("\0\0\0\0", 4), "zeros.toml"), "");
  EXPECT_NE(outcome(replaced("\"pulp\"\nradius", "\"pu\xff\xfelp\"\nradius"), "utf8.toml"), "");
  EXPECT_NE(outcome(replaced("\"pulp\"\nradius", std::string("\"pu\0lp\"\nradius", 11)),
                    "nul.toml"),
            "");
  EXPECT_NE(outcome("", "empty.toml"), "");
}

// Each malformed value is refused by name; line numbers are checked in
// test_case_file.cpp.
TEST(CaseRobustness, MalformedValuesNameTheKey) {
  const std::string huge = "1" + std::string(400, '0');
  struct Bad {
    std::string from, to, key, reason;
  };
  const Bad cases[] = {
      {"radius = \"10 um\"", "radius = \"10 GPa\"", "fibres.radius", "expected a length"},
      {"radius = \"10 um\"", "radius = \"" + huge + " um\"", "fibres.radius", "bad number"},
      {"radius = \"10 um\"", "radius = " + huge, "", "TOML syntax error"},
      {"radius = \"10 um\"", "radius = nan", "fibres.radius", "not a number"},
      {"radius = \"10 um\"", "radius = \"inf m\"", "fibres.radius", "must be finite"},
      {"radius = \"10 um\"", "radius = 1e300", "fibres.radius", "outside the range of a double"},
      {"radius = \"10 um\"", "radius = \"1e-200 m\"", "fibres.points", "more than"},
      {"[0, 0, \"-9.81 m/s^2\"]", "[nan, 0, 0]", "gravity", "not a number"},
      {"[0, 0, \"-9.81 m/s^2\"]", "[0, 0, \"-inf m/s^2\"]", "gravity", "must be finite"},
      {"\"30 GPa\"", "nan", "materials.pulp.youngs_modulus", "not a number"},
      {"\"30 GPa\"", "\"nan GPa\"", "materials.pulp.youngs_modulus",
       "does not start with a number"},
      {"\"30 GPa\"", "\"1e308 GPa\"", "materials.pulp.youngs_modulus", "beyond the range"},
      {"\"30 GPa\"", "\"0e2147483647 GPa\"", "materials.pulp.youngs_modulus", "must be > 0"},
      {"\"30 GPa\"", "\"30 kg/m s^2147483647\"", "materials.pulp.youngs_modulus", "beyond ±12"},
      {"\"30 GPa\"", "\"inf GPa\"", "materials.pulp.youngs_modulus", "must be finite"},
      {"[\"1 mm\", 0, 0]", "[\"1e308 m\", 0, 0], [\"-1e308 m\", 0, 0]", "fibres.points", "length"},
      {"[\"1 mm\", 0, 0]", "[\"1 m\", 0, 0]]\nbead_spacing = \"1e-300 m\"\n#", "fibres.points",
       "more than the 1e+06 a case file may list"},
      {"[\"1 mm\", 0, 0]", "[0, 0, 0]", "fibres.points", "no length"},
      {"[\"1 mm\", 0, 0]", "[\"1 mm\", 0]", "fibres.points", "expected [x, y, z]"},
      {"duration = \"200 us\"", "steps = -9223372036854775808", "stages.steps", "must be > 0"},
      {"duration = \"200 us\"", "steps = 9223372036854775807\nduration = \"1 us\"", "stages.steps",
       "not both"},
      {"[\"-0.1 mm\", \"-0.1 mm\", \"-0.2 mm\"]\nhi = [\"1.1 mm\", \"0.1 mm\", "
       "\"0.1 mm\"]",
       "[0, 0, -1e308]\nhi = [1, 1, 1e308]", "domain.hi", "overflows"},
      {"\"none\"", "{ a = 1 }", "contact.model", "expected a string"},
      {"gravity =", "fibres = 3\ngravity =", "", "TOML syntax error"},
      {"gravity =", "materials = 5\ngravity =", "", "TOML syntax error"},
      {"gravity =", "stages = [1, 2]\ngravity =", "", "TOML syntax error"},
      {"duration = \"200 us\"", "duration = \"1 us\"\n[stages.a.b]", "stages.a", "unknown key"},
      {"type = \"dynamics\"", "type = 5", "stages.type", "expected a string"},
      {"[output]", "[integration]\ncheck_every = 3000000000\n[output]", "integration.check_every",
       "beyond the range of this key"},
      {"model = \"none\"", "model = \"none\"\nexclusion_bonds = 4294967297",
       "contact.exclusion_bonds", "beyond the range of this key"},
  };
  for (const Bad& b : cases) {
    SCOPED_TRACE(b.to);
    const std::string what = outcome(replaced(b.from, b.to), "bad.toml");
    EXPECT_NE(what.find(b.key.empty() ? std::string("bad.toml") : "key '" + b.key + "'"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find(b.reason), std::string::npos) << what;
  }
}

// Infinite only where the default is: strengths ("unbreakable") take inf, a
// modulus does not.
TEST(CaseRobustness, InfiniteOnlyWhereTheDefaultIs) {
  EXPECT_EQ(outcome(replaced("\"30 GPa\"",
                             "\"30 GPa\"\nnormal_strength = \"inf N\"\n"
                             "bending_strength = inf"),
                    "inf.toml"),
            "");
  EXPECT_NE(outcome(replaced("\"30 GPa\"", "inf"), "inf.toml").find("must be finite"),
            std::string::npos);
}

TEST(CaseRobustness, DeeplyNestedValuesAndTables) {
  for (int depth : {65, 300, 100000}) {
    SCOPED_TRACE(depth);
    EXPECT_NE(outcome("x = " + repeated("[", depth) + repeated("]", depth), "arrays.toml"), "");
    EXPECT_NE(outcome("x = " + repeated("{a=", depth) + "1" + repeated("}", depth), "inline.toml"),
              "");
    EXPECT_NE(outcome("[" + repeated("a.", depth) + "a]\n", "headers.toml"), "");
    EXPECT_NE(outcome(repeated("a . ", depth) + "a = 1\n", "dotted.toml"), "");
    EXPECT_NE(outcome(repeated("\"a\".", depth) + "a = 1\n", "quoted.toml"), "");
  }
}

// What a case needs is checked before any work: when it is parsed, or when its scene is set up
// (the time step is known only then). Each error names the file, the line and the key.
namespace {

// A sheet of one fibre over a floor, periodic in x and y, then `stages`.
std::string sheet(const std::string& stages, bool floor = true,
                  const std::string& periodic = "[\"x\", \"y\"]") {
  return R"([domain]
lo = [0, 0, "-0.1 mm"]
hi = ["1 mm", "1 mm", "1 mm"]
periodic = )" +
         periodic + R"(

[materials.pulp]
density = "1500 kg/m^3"
youngs_modulus = "30 GPa"

[[fibres]]
material = "pulp"
radius = "10 um"
points = [["0.1 mm", "0.5 mm", "20 um"], ["0.9 mm", "0.5 mm", "20 um"]]
)" +
         std::string(floor ? R"(
[[walls]]
name = "floor"
point = [0, 0, 0]
normal = [0, 0, 1]
material = "pulp"
)"
                           : "") +
         R"(
[contact]
model = "hertz"
)" + stages;
}

std::string stage(const std::string& type, const std::string& keys = "") {
  return "\n[[stages]]\ntype = \"" + type + "\"\nduration = \"1 us\"\n" + keys;
}

// The line of the first `part` in `text` from character `from` on.
int line_of(const std::string& text, const std::string& part, size_t from = 0) {
  const size_t at = text.find(part, from);
  EXPECT_NE(at, std::string::npos) << part;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
}

// The error of parsing and setting up `text` as "bad.toml", or "".
std::string set_up_error(const std::string& text) {
  try {
    parse_case(text, "bad.toml").set_up();
    return "";
  } catch (const Error& e) {
    return e.what();
  }
}

::testing::AssertionResult contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "\"" << text << "\" does not contain \"" << part << "\"";
}

// `fibrenet ARGS` (the command next to these tests); its exit status, stdout and stderr.
struct Command {
  int status = -1;
  std::string out, err;
};
Command fibrenet(const std::string& args) {
  const fs::path dir =
      fs::temp_directory_path() /
      ("fibrenet_cli_" +
       std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
  fs::create_directories(dir);
  const std::string command = std::string(FIBRENET_BINARY_DIR) + "/dem/fibrenet " + args + " >" +
                              (dir / "out").string() + " 2>" + (dir / "err").string();
  const int status = std::system(command.c_str());
  Command c{WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_file(dir / "out"),
            read_file(dir / "err")};
  fs::remove_all(dir);
  return c;
}

bool have_fibrenet() { return fs::exists(std::string(FIBRENET_BINARY_DIR) + "/dem/fibrenet"); }

// `text` written to a file of the temporary directory; its path.
std::string written(const std::string& text, const std::string& name) {
  const fs::path p = fs::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p.string();
}

}  // namespace

TEST(CaseRobustness, StageNeedsOfTheSceneAreCheckedAtTheStagesLine) {
  struct Bad {
    std::string text, reason;
    int line;  // of the stage at fault
  };
  const auto at = [](const std::string& text, const std::string& type, bool second = false) {
    return line_of(text, "type = \"" + type + "\"",
                   second ? text.find("type = \"" + type + "\"") + 1 : 0);
  };
  std::vector<Bad> cases;
  const auto bad = [&](const std::string& text, const std::string& type, const std::string& reason,
                       bool second = false) {
    cases.push_back({text, reason, at(text, type, second)});
  };

  bad(sheet(stage("zd_compression"), false), "zd_compression", "floor");
  bad(sheet(stage("press", "target_thickness = \"10 um\"\n"), false), "press", "floor");
  bad(sheet(stage("emboss",
                  "target_thickness = \"10 um\"\npattern_height = \"5 um\"\n"
                  "pattern_radius = \"50 um\"\npattern_pitch = \"200 um\"\n"),
            false),
      "emboss", "floor");
  bad(sheet(stage("tensile"), true, "[\"y\"]"), "tensile", "periodic in x and y");
  bad(sheet(stage("zd_compression"), true, "[\"x\"]"), "zd_compression", "periodic in x and y");
  bad(sheet(stage("tensile", "grip_length = \"0.5 mm\"\n")), "tensile", "leaves no gauge");
  // A tensile test that does not restore the sheet leaves it cut open in x, without walls.
  bad(sheet(stage("tensile", "restore = false\n") + stage("zd_compression")), "zd_compression",
      "periodic in x and y");
  bad(sheet(stage("tensile", "restore = false\n") + stage("dynamics") + stage("press")), "press",
      "periodic in x and y");
  // Only a press that releases a platen held by an earlier one may have no target.
  bad(sheet(stage("press")), "press", "give target_thickness or target_pressure");
  bad(sheet(stage("press", "target_thickness = \"10 um\"\n") + stage("press")), "press",
      "give target_thickness or target_pressure", true);
  const std::string generate =
      "slab_bottom = 0\nslab_top = \"0.5 mm\"\nfibre_count = 1\n"
      "[[stages.furnish]]\nlength = \"0.5 mm\"\nmaterial = ";
  bad(sheet(stage("generate", generate + "\"nylon\"\n")), "generate", "\"nylon\"");
  bad(sheet(stage("generate", generate + "\"pulp\"\n"), true, "[\"x\"]"), "generate",
      "periodic in x and y");
  for (const Bad& b : cases) {
    SCOPED_TRACE(b.text);
    const std::string what = outcome(b.text, "bad.toml");
    EXPECT_TRUE(contains(what, "bad.toml:" + std::to_string(b.line) + ": key 'stages.type': "));
    EXPECT_TRUE(contains(what, b.reason));
  }
  // Chains whose stages find what they need.
  const std::string chain =
      sheet(stage("press", "target_thickness = \"10 um\"\nrelease = false\n") +
            stage("bond", "youngs_modulus = \"1 GPa\"\n") + stage("press") +
            stage("zd_compression") + stage("tensile"));
  EXPECT_EQ(outcome(chain, "good.toml"), "");
  // From a later stage on, against another scene (a loaded checkpoint's): here one without walls.
  const Case c = parse_case(chain, "good.toml");
  System bare = c.system;
  bare.edit().walls.clear();
  EXPECT_NO_THROW(check_stages(c, bare, 4));
  try {
    check_stages(c, bare, 3);
    ADD_FAILURE() << "zd_compression ran without a floor";
  } catch (const Error& e) {
    EXPECT_TRUE(contains(e.what(), "good.toml:" + std::to_string(at(chain, "zd_compression")) +
                                       ": key 'stages.type': stage \"zd_compression\": the "
                                       "network needs a floor"));
  }
}

TEST(CaseRobustness, OverlappingBeadsAreRefusedWithBothItems) {
  const std::string hertz = replaced("model = \"none\"", "model = \"hertz\"");
  const size_t from = hertz.find("[[fibres]]"), to = hertz.find("[contact]");
  const std::string fibre = hertz.substr(from, to - from);
  const std::string twice = hertz.substr(0, to) + fibre + hertz.substr(to);
  const int first = line_of(twice, "points ="), second = line_of(twice, "points =", to);
  std::string what = outcome(twice, "bad.toml");
  EXPECT_TRUE(contains(what, "bad.toml:" + std::to_string(second) +
                                 ": key 'fibres.points': bead 0 of fibres[1] overlaps bead 0 of "
                                 "fibres[0] (line " +
                                 std::to_string(first) + ") by 200 % of their contact radius"));
  const std::string spheres =
      "[[spheres]]\nmaterial = \"pulp\"\nradius = \"10 um\"\n"
      "positions = [[0, \"50 um\", 0], [\"5 um\", \"50 um\", 0]]\n\n";
  const std::string with_spheres = hertz.substr(0, to) + spheres + hertz.substr(to);
  what = outcome(with_spheres, "bad.toml");
  EXPECT_TRUE(contains(what, "bad.toml:" + std::to_string(line_of(with_spheres, "positions =")) +
                                 ": key 'spheres.positions': sphere 1 of spheres[0] overlaps "
                                 "sphere 0 of spheres[0]"));
  EXPECT_TRUE(contains(what, "by 150 %"));
  // Beads of one fibre overlap their neighbours along it by design: those within
  // contact.exclusion_bonds never touch; the others do.
  const std::string dense = replaced("model = \"none\"", "model = \"hertz\"\nexclusion_bonds = 2");
  EXPECT_EQ(outcome(dense.substr(0, dense.find("fixed_beads")) + "bead_spacing = \"10 um\"\n" +
                        dense.substr(dense.find("fixed_beads")),
                    "good.toml"),
            "");
  const std::string none = replaced("model = \"none\"", "model = \"hertz\"\nexclusion_bonds = 0");
  what = outcome(none.substr(0, none.find("fixed_beads")) + "bead_spacing = \"10 um\"\n" +
                     none.substr(none.find("fixed_beads")),
                 "bad.toml");
  EXPECT_TRUE(contains(what, "bead 1 of fibres[0] overlaps bead 0 of fibres[0]"));
  EXPECT_TRUE(contains(what, "exclusion_bonds"));
  // Touching beads (2a apart) and overlaps without a contact law are no error.
  EXPECT_EQ(outcome(hertz.substr(0, to) +
                        "[[spheres]]\nmaterial = \"pulp\"\nradius = \"10 um\"\n"
                        "positions = [[0, \"50 um\", 0], [\"20 um\", \"50 um\", 0]]\n\n" +
                        hertz.substr(to),
                    "good.toml"),
            "");
  const std::string no_contact = valid_case();
  EXPECT_EQ(outcome(no_contact.substr(0, no_contact.find("[contact]")) + fibre +
                        no_contact.substr(no_contact.find("[contact]")),
                    "good.toml"),
            "");
}

TEST(CaseRobustness, OutputIntervalsBelowTheStepAndHugeStepCountsAreRefused) {
  struct Bad {
    std::string from, to, key, reason;
  };
  const Bad cases[] = {
      {"snapshot_every = \"10 us\"", "snapshot_every = \"1e-30 s\"", "output.snapshot_every",
       "below the time step"},
      {"snapshot_every = \"10 us\"", "timeseries_every = \"1e-30 s\"", "output.timeseries_every",
       "below the time step"},
      {"snapshot_every = \"10 us\"", "checkpoint_every = \"1e-30 s\"", "output.checkpoint_every",
       "below the time step"},
      {"duration = \"200 us\"", "duration = \"1e300 s\"", "stages.duration", "steps, more than"},
      {"duration = \"200 us\"", "duration = \"8e9 s\"", "stages.duration", "steps, more than"},
      {"duration = \"200 us\"", "steps = 9223372036854775807", "stages.steps", "steps, more than"},
  };
  for (const Bad& b : cases) {
    SCOPED_TRACE(b.to);
    const std::string text = replaced(b.from, b.to);
    EXPECT_TRUE(contains(set_up_error(text), "bad.toml:" + std::to_string(line_of(text, b.to)) +
                                                 ": key '" + b.key + "': "));
    EXPECT_TRUE(contains(set_up_error(text), b.reason));
  }
  EXPECT_EQ(set_up_error(replaced("duration = \"200 us\"", "duration = \"1 s\"")), "");
  // At the time step of a loaded checkpoint (fibrenet run --from).
  const Case c = parse_case(valid_case(), "case.toml");
  const int snapshot = line_of(valid_case(), "snapshot_every"),
            duration = line_of(valid_case(), "duration");
  auto schedule_error = [&](double dt) {
    try {
      check_schedule(c, dt);
      return std::string();
    } catch (const Error& e) {
      return std::string(e.what());
    }
  };
  EXPECT_EQ(schedule_error(1e-9), "");
  EXPECT_TRUE(contains(schedule_error(1e-3), "case.toml:" + std::to_string(snapshot) +
                                                 ": key 'output.snapshot_every': 10 µs is below "
                                                 "the time step 1 ms"));
  EXPECT_TRUE(contains(schedule_error(1e-40),
                       "case.toml:" + std::to_string(duration) + ": key 'stages.duration': "));
}

TEST(CaseRobustness, ADirectoryIsNoCaseFile) {
  const fs::path dir = fs::temp_directory_path() / "fibrenet_case_directory";
  fs::create_directories(dir);
  try {
    read_case(dir.string());
    ADD_FAILURE() << "a directory was read as a case";
  } catch (const Error& e) {
    EXPECT_TRUE(contains(e.what(), dir.string() + ": is a directory, not a case file"));
  }
  fs::remove_all(dir);
}

TEST(CaseRobustness, SafetyIsAFractionAboveZero) {
  for (const char* safety : {"0", "-0.1", "1.5"}) {
    SCOPED_TRACE(safety);
    const std::string text =
        replaced("[output]", "[integration]\nsafety = " + std::string(safety) + "\n\n[output]");
    EXPECT_TRUE(contains(outcome(text, "bad.toml"),
                         "bad.toml:" + std::to_string(line_of(text, "safety =")) +
                             ": key 'integration.safety': must be in (0, 1]"));
  }
  EXPECT_EQ(outcome(replaced("[output]", "[integration]\nsafety = 1\n\n[output]"), "good.toml"),
            "");
}

TEST(CaseRobustness, BeadsOutsideANonPeriodicBoxAreAWarning) {
  const std::string text = replaced("[\"1 mm\", 0, 0]]", "[\"2.01 mm\", 0, 0]]");
  const std::string path = written(text, "fibrenet_outside.toml");
  ::testing::internal::CaptureStderr();
  read_case(path);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_TRUE(contains(err, "fibrenet: warning: " + path + ":" +
                                std::to_string(line_of(text, "points =")) +
                                ": key 'fibres.points': bead 56 of fibres[0] is outside the box "
                                "in x"));
  fs::remove(path);
  ::testing::internal::CaptureStderr();
  read_case(written(valid_case(), "fibrenet_inside.toml"));
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  fs::remove(fs::temp_directory_path() / "fibrenet_inside.toml");
}

TEST(CaseRobustness, HugeValuesAreCutInMessages) {
  const std::string mb(1 << 20, '7');
  for (const std::string& text :
       {replaced("model = \"none\"", "model = \"" + mb + "\""),
        replaced("radius = \"10 um\"", "radius = \"1" + mb + "x um\""),
        replaced("radius = \"10 um\"", "radius = \"10 " + mb + "\""),
        replaced("[0, 0, \"-9.81 m/s^2\"]", "[" + repeated("1, ", 1 << 18) + "1]"),
        replaced("radius = \"10 um\"", "radius = \"10 um\"\nx" + mb + " = 1")}) {
    const std::string what = outcome(text, "bad.toml");
    EXPECT_LT(what.size(), 600u) << what.substr(0, 600);
    EXPECT_NE(what.find("…"), std::string::npos) << what.substr(0, 600);
  }
}

TEST(CaseRobustness, UsageErrorsExitWithStatus2) {
  if (!have_fibrenet()) GTEST_SKIP() << "no fibrenet command built";
  for (const char* args :
       {"", "check", "bogus", "run --np x case.toml", "check a.toml --frobnicate"}) {
    SCOPED_TRACE(args);
    const Command c = fibrenet(args);
    EXPECT_EQ(c.status, 2) << c.err;
    EXPECT_EQ(c.err.rfind("fibrenet: error: ", 0), 0u) << c.err;
  }
  EXPECT_EQ(fibrenet("--help").status, 0);
  EXPECT_EQ(fibrenet("check /nonexistent.toml").status, 1);
}

TEST(CaseRobustness, CheckShowsTheStepsOfMassScaledStages) {
  if (!have_fibrenet()) GTEST_SKIP() << "no fibrenet command built";
  const std::string path =
      written(sheet(stage("dynamics") + stage("zd_compression", "mass_scaling = 100\n")),
              "fibrenet_mass_scaling.toml");
  const Command c = fibrenet("check " + path);
  fs::remove(path);
  ASSERT_EQ(c.status, 0) << c.err;
  auto steps = [&](const std::string& stage) {
    const size_t at = c.out.find("stage       " + stage + " (");
    EXPECT_NE(at, std::string::npos) << c.out;
    return std::stoll(c.out.substr(c.out.find("): ", at) + 3));
  };
  EXPECT_NEAR(static_cast<double>(steps("dynamics")) / steps("zd_compression"), 10, 0.2) << c.out;
  EXPECT_TRUE(contains(c.out, "masses × 100"));
}

TEST(CaseRobustness, CheckWithoutAStiffInteraction) {
  if (!have_fibrenet()) GTEST_SKIP() << "no fibrenet command built";
  // One bead, no contact law, a given step.
  std::string given = replaced("points = [[0, 0, 0], [\"1 mm\", 0, 0]]", "beads = [[0, 0, 0]]");
  given.replace(given.find("fixed_beads"), 0, "#");
  given.replace(given.find("[output]"), 0, "[integration]\ndt = \"1 us\"\n\n");
  const std::string path = written(given, "fibrenet_no_interaction.toml");
  const Command c = fibrenet("check " + path);
  fs::remove(path);
  ASSERT_EQ(c.status, 0) << c.err;
  EXPECT_FALSE(contains(c.out, "inf")) << c.out;
  EXPECT_TRUE(contains(c.out, "no stiff interaction")) << c.out;
  EXPECT_TRUE(contains(c.out, "dt          1 µs (given)")) << c.out;
}
