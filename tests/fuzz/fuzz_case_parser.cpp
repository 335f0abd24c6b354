// libFuzzer target of the case-file parser (docs/stability.md, "Fuzzing"): any
// byte string given to parse_case either parses, and its resolved case writes
// back as TOML, or throws fibredem::Error. Anything else (a crash, a sanitizer
// report, another exception) is a finding.
#include "fibredem/case/case_file.hpp"
#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    fibredem::parse_case(text, "fuzz.toml").resolved_toml();
  } catch (const fibredem::Error&) {}
  return 0;
}
