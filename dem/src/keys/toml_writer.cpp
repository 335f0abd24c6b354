// Writes a TOML document with every float in its shortest exact form (toml++ prints 17 digits,
// "0.10000000000000001"), for the resolved case.
#include "fibredem/keys/parameters.hpp"
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <sstream>

namespace fibredem {

namespace {

bool table_array(const toml::node& n) { return n.is_array_of_tables() && !n.as_array()->empty(); }

std::string key_text(std::string_view k) {
  const bool bare = !k.empty() && k.find_first_not_of(
                                      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnop"
                                      "qrstuvwxyz0123456789_-") == k.npos;
  if (bare) return std::string(k);
  std::ostringstream os;
  os << toml::value<std::string>(std::string(k));
  return os.str();
}

std::string value_text(const toml::node& n) {
  if (const auto* f = n.as_floating_point()) {
    const double v = f->get();
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    std::string s = fmt::format("{}", v);
    if (s.find_first_of(".e") == std::string::npos) s += ".0";
    return s;
  }
  if (const auto* a = n.as_array()) {
    std::string s = "[";
    for (const toml::node& e : *a) s += (s.size() > 1 ? ", " : "") + value_text(e);
    return s + "]";
  }
  std::ostringstream os;
  n.visit([&](const auto& v) { os << v; });
  return os.str();
}

void emit(std::string& out, const toml::table& t, const std::string& prefix) {
  for (const auto& [k, n] : t)
    if (!n.is_table() && !table_array(n)) out += key_text(k.str()) + " = " + value_text(n) + "\n";
  for (const auto& [k, n] : t) {
    const std::string name = prefix + key_text(k.str());
    if (n.is_table()) {
      const toml::table& sub = *n.as_table();
      const bool only_tables =
          !sub.empty() && std::all_of(sub.begin(), sub.end(), [](const auto& kv) {
            return kv.second.is_table() || table_array(kv.second);
          });
      if (!only_tables) out += "\n[" + name + "]\n";  // implied by its sub-tables' headers
      emit(out, sub, name + ".");
    } else if (table_array(n)) {
      for (const toml::node& e : *n.as_array()) {
        out += "\n[[" + name + "]]\n";
        emit(out, *e.as_table(), name + ".");
      }
    }
  }
}

}  // namespace

std::string to_toml(const toml::table& t) {
  std::string out;
  emit(out, t, "");
  return out;
}

}  // namespace fibredem
