#include "fibredem/keys/parameters.hpp"

namespace fibredem {

const Parameter* TableSchema::find(std::string_view key) const {
  for (const Parameter& p : keys)
    if (p.key == key) return &p;
  return nullptr;
}

std::string TableSchema::key_list() const {
  std::string out;
  for (const Parameter& p : keys) out += (out.empty() ? "" : ", ") + p.key;
  return out;
}

}  // namespace fibredem
