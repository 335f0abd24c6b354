#include "case/provenance.hpp"
#include "fibredem/keys/parameters.hpp"
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <vector>
#include <sstream>

namespace fibredem::provenance {

namespace {

std::string text(const toml::node& n) {  // toml++ prints floats with 17 digits: exact
  std::ostringstream os;
  n.visit([&](const auto& v) { os << v; });
  return os.str();
}

std::string shown(const toml::node* n) {
  if (!n) return "not set";
  const std::string s = text(*n);
  return s.size() > 60 ? s.substr(0, 57) + "..." : s;
}

using Found = std::vector<std::string>;

void difference(const toml::node* was, const toml::node* is, const std::string& at, Found& out);

std::string key_at(const std::string& at, std::string_view k) {
  return at.empty() ? std::string(k) : at + "." + std::string(k);
}

void table_difference(const toml::table& was, const toml::table& is, const std::string& at,
                      Found& out) {
  for (const auto& [k, n] : was) difference(&n, is.get(k.str()), key_at(at, k.str()), out);
  for (const auto& [k, n] : is)
    if (!was.contains(k.str())) difference(nullptr, &n, key_at(at, k.str()), out);
}

void difference(const toml::node* was, const toml::node* is, const std::string& at, Found& out) {
  if (was && is && was->is_table() && is->is_table())
    return table_difference(*was->as_table(), *is->as_table(), at, out);
  if (was && is && was->is_array_of_tables() && is->is_array_of_tables()) {
    const toml::array &a = *was->as_array(), &b = *is->as_array();
    for (size_t k = 0; k < std::min(a.size(), b.size()); ++k)
      difference(a.get(k), b.get(k), fmt::format("{}[{}]", at, k), out);
    if (a.size() != b.size())
      out.push_back(fmt::format("{} had {} entries, has {} now", at, a.size(), b.size()));
    return;
  }
  if (was && is && was->type() == is->type() && text(*was) == text(*is)) return;
  out.push_back(fmt::format("{} was {}, is {} now", at, shown(was), shown(is)));
}

}  // namespace

toml::table state_defining(const toml::table& resolved, size_t stages) {
  toml::table t = resolved;
  t.erase("output");
  t.erase("parallel");
  if (toml::table* in = t["integration"].as_table()) in->erase("threads");
  if (toml::array* st = t["stages"].as_array())
    while (st->size() > stages) st->pop_back();
  return t;
}

std::string to_text(const toml::table& t) { return to_toml(t); }

toml::table parse(const std::string& text, const std::string& file) {
  try {
    return toml::parse(text, std::string_view(file));
  } catch (const toml::parse_error& e) {
    throw Error(fmt::format("{}: the case it records is not TOML: {}", file, e.description()));
  }
}

std::string differences(const toml::table& recorded, const toml::table& now) {
  constexpr size_t kShown = 6;
  Found found;
  table_difference(recorded, now, "", found);
  if (found.size() > kShown) {
    const size_t more = found.size() - kShown;
    found.resize(kShown);
    found.push_back(fmt::format("and {} more", more));
  }
  return fmt::format("{}", fmt::join(found, "; "));
}

}  // namespace fibredem::provenance
