// Malformed case files (docs/stability.md, "Fuzzing"): any input parses, or is
// a fibredem::Error naming the file (and the key, where one is at fault); never
// a crash or another exception. Inputs: the fuzz corpus (tests/fuzz/corpus),
// the shipped cases as they are, truncated and with bytes overwritten, and
// hand-made malformed cases.
#include "fibredem/case_file.hpp"
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <random>
#include <sstream>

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
// message, which must start with the file's name. Any other exception escapes
// and fails the test.
std::string outcome(const std::string& text, const std::string& name) {
  try {
    parse_case(text, name).resolved_toml();
    return "";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(name + ":", 0), 0u)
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

std::vector<fs::path> shipped_cases() {
  std::vector<fs::path> v;
  for (const auto& e : fs::directory_iterator(fs::path(FIBRENET_SOURCE_DIR) / "cases"))
    if (fs::exists(e.path() / "case.toml")) v.push_back(e.path() / "case.toml");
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
    const std::string text = read_file(p), name = p.parent_path().filename().string() + ".toml";
    ASSERT_EQ(outcome(text, name), "");
    for (size_t n = 0; n < text.size(); n += 5) outcome(text.substr(0, n), name);
    for (int k = 0; k < 400; ++k) {  // one byte overwritten by a random one
      std::string t = text;
      t[rng() % t.size()] = static_cast<char>(rng());
      outcome(t, name);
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
  EXPECT_NE(
      outcome(replaced("\"pulp\"\nradius", std::string("\"pu\0lp\"\nradius", 11)), "nul.toml"), "");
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
      {"model = \"none\"", "model = \"none\"\nexclusion_bonds = 4294967297", "contact.exclusion_bonds",
       "beyond the range of this key"},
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
