// Reading one case-file table against its declarations: unknown keys, types, units, bounds,
// defaults, and the resolved record of every value read.
#include "fibredem/keys/parameters.hpp"
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <limits>
#include <sstream>

namespace fibredem {

namespace {

using T = Parameter::Type;

// Optimal string alignment distance (Levenshtein with transpositions).
size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::vector<size_t>> d(a.size() + 1, std::vector<size_t>(b.size() + 1));
  for (size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (size_t i = 1; i <= a.size(); ++i)
    for (size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min(
          {d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

std::string quoted_list(const std::vector<std::string>& v) {
  std::string out;
  for (const std::string& s : v) out += fmt::format("{}\"{}\"", out.empty() ? "" : ", ", s);
  return out;
}

// A value as written in TOML, for messages (cut to an excerpt).
std::string toml_text(const toml::node& n) {
  std::ostringstream os;
  n.visit([&](const auto& v) { os << v; });
  return excerpt(os.str());
}

toml::array to_array(const Vec3& v) { return toml::array{v[0], v[1], v[2]}; }

}  // namespace

std::string nearest(std::string_view word, const std::vector<std::string>& candidates) {
  std::string best;
  size_t best_d = std::max<size_t>(1, word.size() / 3) + 1;
  for (const std::string& c : candidates) {
    const size_t most = std::max<size_t>(1, std::min(word.size(), c.size()) / 3);
    if (std::max(word.size(), c.size()) - std::min(word.size(), c.size()) > most)
      continue;  // the distance is at least the difference in length
    const size_t d = edit_distance(word, c);
    if (d < best_d && d <= most) {
      best = c;
      best_d = d;
    }
  }
  return best;
}

Section::Section(const toml::table& table, TableSchema schema, std::string path, bool check_keys)
    : table_(table), schema_(std::move(schema)), path_(std::move(path)) {
  if (!check_keys) return;
  std::vector<std::string> valid;
  for (const Parameter& p : schema_.keys) valid.push_back(p.key);
  for (const auto& [key, node] : table_)
    if (!schema_.find(key.str())) {
      const std::string guess = nearest(key.str(), valid);
      fail(key.str(), fmt::format("unknown key{}; valid keys of {}: {}",
                                  guess.empty() ? "" : fmt::format(" (did you mean '{}'?)", guess),
                                  schema_.header, schema_.key_list()));
    }
}

std::string Section::where(std::string_view key) const {
  const toml::node* n = table_.get(key);
  const toml::source_region& src = n ? n->source() : table_.source();
  // The file of the key itself: with a base (compose_case), a table's keys come from several.
  const toml::source_region& file = src.path ? src : table_.source();
  const std::string name = file.path ? *file.path : std::string("case");
  const std::string full =
      excerpt(path_.empty() ? std::string(key) : fmt::format("{}.{}", path_, key));
  if (src.begin.line == 0) return fmt::format("{}: key '{}'", name, full);
  return fmt::format("{}:{}: key '{}'", name, src.begin.line, full);
}

void Section::fail(std::string_view key, std::string_view reason) const {
  throw Error(fmt::format("{}: {}", where(key), reason));
}

const Parameter& Section::declared(std::string_view key, Parameter::Type type) const {
  const Parameter* p = schema_.find(key);
  if (!p || p->type != type)
    throw std::logic_error(fmt::format("{} has no key '{}' of that type", schema_.header, key));
  return *p;
}

const toml::node& Section::given_or_default(const Parameter& p) {
  if (const toml::node* n = table_.get(p.key)) return *n;
  if (p.required()) fail(p.key, fmt::format("missing required key ({})", p.meaning));
  if (p.derived())
    throw std::logic_error(
        fmt::format("'{}' has a derived default: read it with that value", p.key));
  if (!defaults_.contains(p.key)) defaults_.insert(p.key, toml::parse("v = " + p.fallback));
  return *defaults_[p.key]["v"].node();
}

void Section::check_bound(double v, const Parameter& p, std::string_view key) const {
  using B = Parameter::Bound;
  if (p.bound == B::Positive && !(v > 0)) fail(key, fmt::format("must be > 0, got {}", v));
  if (p.bound == B::NonNegative && !(v >= 0)) fail(key, fmt::format("must be ≥ 0, got {}", v));
  if (p.bound == B::Fraction && !(v >= 0 && v <= 1))
    fail(key, fmt::format("must be in [0, 1], got {}", v));
  if (p.bound == B::PositiveFraction && !(v > 0 && v <= 1))
    fail(key, fmt::format("must be in (0, 1], got {}", v));
}

double Section::to_quantity(const toml::node& n, const Parameter& p, std::string_view key) const {
  double v = 0;
  if (const auto* f = n.as_floating_point()) {
    v = f->get();
  } else if (const auto* i = n.as_integer()) {
    v = static_cast<double>(i->get());
  } else if (const auto* s = n.as_string()) {
    Quantity q;
    try {
      q = parse_quantity(s->get());
    } catch (const Error& e) {
      fail(key, e.what());
    }
    if (q.dimension != p.dimension)
      fail(key, fmt::format("expected {}, got \"{}\" ({})", describe(p.dimension),
                            excerpt(s->get()), describe(q.dimension, false)));
    v = q.value;
  } else {
    fail(key, fmt::format("expected {}, got {}", describe(p.dimension), toml_text(n)));
  }
  if (std::isnan(v)) fail(key, "is not a number (nan)");
  // Infinite only where the declared default is (a strength or limit: "none").
  if (std::isinf(v) && p.fallback != "inf" && p.fallback != "-inf")
    fail(key, fmt::format("must be finite, got {}", v));
  check_bound(v, p, key);
  return v;
}

Vec3 Section::to_vector(const toml::node& n, const Parameter& p, std::string_view key) const {
  const toml::array* a = n.as_array();
  if (!a || a->size() != 3)
    fail(key,
         fmt::format("expected [x, y, z] ({} each), got {}", describe(p.dimension), toml_text(n)));
  Parameter component = p;
  component.bound = Parameter::Bound::None;
  component.fallback = kRequired;  // no infinite components
  Vec3 v;
  for (int k = 0; k < 3; ++k) v[k] = to_quantity(*a->get(k), component, key);
  return v;
}

double Section::quantity(std::string_view key) {
  const Parameter& p = declared(key, T::Quantity);
  const double v = to_quantity(given_or_default(p), p, key);
  resolved.insert_or_assign(key, v);
  return v;
}

double Section::quantity(std::string_view key, double derived) {
  if (!has(key)) {
    resolved.insert_or_assign(key, derived);
    return derived;
  }
  return quantity(key);
}

std::optional<double> Section::quantity_or_auto(std::string_view key) {
  const Parameter& p = declared(key, T::Quantity);
  const toml::node& n = given_or_default(p);
  if (const auto* s = n.as_string())
    if (std::find(p.choices.begin(), p.choices.end(), s->get()) != p.choices.end()) {
      resolved.insert_or_assign(key, s->get());
      return std::nullopt;
    }
  const double v = to_quantity(n, p, key);
  resolved.insert_or_assign(key, v);
  return v;
}

int64_t Section::integer(std::string_view key) {
  const Parameter& p = declared(key, T::Integer);
  const toml::node& n = given_or_default(p);
  if (!n.is_integer()) fail(key, fmt::format("expected an integer, got {}", toml_text(n)));
  const int64_t v = n.as_integer()->get();
  check_bound(static_cast<double>(v), p, key);
  resolved.insert_or_assign(key, v);
  return v;
}

int Section::small_integer(std::string_view key) {
  const int64_t v = integer(key);
  if (v > std::numeric_limits<int>::max() || v < std::numeric_limits<int>::min())
    fail(key, fmt::format("{} is beyond the range of this key (|value| ≤ {})", v,
                          std::numeric_limits<int>::max()));
  return static_cast<int>(v);
}

bool Section::boolean(std::string_view key) {
  const Parameter& p = declared(key, T::Boolean);
  const toml::node& n = given_or_default(p);
  if (!n.is_boolean()) fail(key, fmt::format("expected true or false, got {}", toml_text(n)));
  resolved.insert_or_assign(key, n.as_boolean()->get());
  return n.as_boolean()->get();
}

std::string Section::file(std::string_view key) {
  const std::string given = text(key);
  if (given.empty()) return given;
  const toml::node* n = table_.get(key);
  const toml::source_region& src = n ? n->source() : table_.source();
  const toml::source_region& holder = src.path ? src : table_.source();
  std::filesystem::path p(given);
  if (p.is_relative() && holder.path) p = std::filesystem::path(*holder.path).parent_path() / p;
  const std::string full = std::filesystem::absolute(p).lexically_normal().string();
  resolved.insert_or_assign(key, full);
  return full;
}

std::string Section::text(std::string_view key) {
  const Parameter& p = declared(key, T::Text);
  const toml::node& n = given_or_default(p);
  if (!n.is_string()) fail(key, fmt::format("expected a string, got {}", toml_text(n)));
  const std::string v = n.as_string()->get();
  if (!p.choices.empty()) index_in(key, v, p.choices);
  resolved.insert_or_assign(key, v);
  return v;
}

std::string Section::text(std::string_view key, const std::string& derived) {
  if (!has(key)) {
    resolved.insert_or_assign(key, derived);
    return derived;
  }
  return text(key);
}

size_t Section::position(std::string_view key, const std::vector<std::string>& names) {
  return index_in(key, text(key), names);
}

size_t Section::index_in(std::string_view key, const std::string& value,
                         const std::vector<std::string>& options) const {
  const auto it = std::find(options.begin(), options.end(), value);
  if (it != options.end()) return static_cast<size_t>(it - options.begin());
  const std::string guess = nearest(value, options);
  fail(key, fmt::format("unknown value \"{}\"{}; valid values: {}", excerpt(value),
                        guess.empty() ? "" : fmt::format(" (did you mean \"{}\"?)", guess),
                        quoted_list(options)));
}

Vec3 Section::vector(std::string_view key) {
  const Parameter& p = declared(key, T::Vector);
  const Vec3 v = to_vector(given_or_default(p), p, key);
  resolved.insert_or_assign(key, to_array(v));
  return v;
}

std::vector<Vec3> Section::points(std::string_view key) {
  const Parameter& p = declared(key, T::Points);
  const toml::node& n = given_or_default(p);
  const toml::array* a = n.as_array();
  if (!a) fail(key, fmt::format("expected a list of points [[x, y, z], …], got {}", toml_text(n)));
  std::vector<Vec3> v;
  toml::array out;
  for (const toml::node& e : *a) {
    v.push_back(to_vector(e, p, key));
    out.push_back(to_array(v.back()));
  }
  resolved.insert_or_assign(key, std::move(out));
  return v;
}

std::vector<int64_t> Section::indices(std::string_view key) {
  const Parameter& p = declared(key, T::Indices);
  const toml::node& n = given_or_default(p);
  const toml::array* a = n.as_array();
  if (!a || !(a->empty() || a->is_homogeneous<int64_t>()))
    fail(key, fmt::format("expected a list of integers, got {}", toml_text(n)));
  std::vector<int64_t> v;
  for (const toml::node& e : *a) v.push_back(e.as_integer()->get());
  resolved.insert_or_assign(key, *a);
  return v;
}

std::vector<std::string> Section::names(std::string_view key) {
  const Parameter& p = declared(key, T::Names);
  const toml::node& n = given_or_default(p);
  const toml::array* a = n.as_array();
  if (!a || !(a->empty() || a->is_homogeneous<std::string>()))
    fail(key, fmt::format("expected a list of strings, got {}", toml_text(n)));
  std::vector<std::string> v;
  for (const toml::node& e : *a) {
    v.push_back(e.as_string()->get());
    if (!p.choices.empty()) index_in(key, v.back(), p.choices);
  }
  resolved.insert_or_assign(key, *a);
  return v;
}

const toml::table& Section::table(std::string_view key) {
  const Parameter& p = declared(key, T::Table);
  const toml::node& n = given_or_default(p);
  if (!n.is_table()) fail(key, fmt::format("expected a table [{}]", key));
  return *n.as_table();
}

const toml::array& Section::tables(std::string_view key) {
  const Parameter& p = declared(key, T::Tables);
  const toml::node& n = given_or_default(p);
  if (!n.is_array() || !(n.as_array()->empty() || n.is_array_of_tables()))
    fail(key, fmt::format("expected tables [[{}]]", key));
  return *n.as_array();
}

}  // namespace fibredem
