// A case file with its bases (docs/case_files.md, "Bases"): `base = "PATH"` names a case file
// that this one extends (PATH relative to the file that says it), `remove = ["a.b", …]` paths
// of the base to delete; then this file's tables merge into the base's key by key, a table
// given for an array merges into the entries it names (by index or by name), and any other value
// replaces the base's.
#pragma once
#include <string>
#include <toml++/toml.h>

namespace fibredem {

// The document of the case file `file_name` (its text `text`) with its chain of bases merged in,
// without `base` and `remove`. Every node keeps the file and line it was written at, for the
// messages of later errors. A syntax error, a base that is not a string, is missing or is in the
// chain already (a cycle), and a path that names nothing are Errors naming the file, the line,
// the key and the reason.
toml::table compose_case(std::string_view text, const std::string& file_name);

}  // namespace fibredem
