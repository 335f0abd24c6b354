// What determines the state a checkpoint holds: the resolved scene (every table but [output],
// and without integration.threads, which changes how a run is computed, not what) and the
// resolved [[stages]] entries up to the stage that wrote it. A checkpoint records it as TOML;
// a run that starts from the checkpoint compares it with its own case.
#pragma once
#include <string>
#include <toml++/toml.h>

namespace fibredem::provenance {

toml::table state_defining(const toml::table& resolved, size_t stages);
std::string to_text(const toml::table& t);
toml::table parse(const std::string& text, const std::string& file);  // Error naming the file
// "" when both are equal; else the keys that differ, with both values, in table order
// (e.g. "materials.pulp.youngs_modulus was 30000000000.0, is 35000000000.0 now; …").
std::string differences(const toml::table& recorded, const toml::table& now);

}  // namespace fibredem::provenance
