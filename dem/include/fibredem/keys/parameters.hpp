// Declared case-file parameters: every key of every table states its
// type, dimension, default and meaning. Unknown keys are errors; every value read is converted to
// SI, checked and recorded with the defaults filled in (the resolved case); docs/parameters.md is
// generated from these declarations (`fibrenet params --markdown`).
#pragma once
#include "fibredem/types.hpp"
#include "fibredem/keys/units.hpp"
#include <optional>
#include <string_view>
#include <toml++/toml.h>

namespace fibredem {

struct Parameter {
  enum class Type {
    Quantity,
    Integer,
    Boolean,
    Text,
    Vector,
    Points,
    Indices,
    Names,
    Table,
    Tables
  };
  enum class Bound { None, Positive, NonNegative, Fraction, PositiveFraction };
  std::string key;
  Type type;
  Dimension dimension;   // Quantity, Vector, Points
  std::string fallback;  // the default as a TOML value; kRequired; or "= <how it is derived>"
  std::string meaning;
  Bound bound = Bound::None;
  std::vector<std::string> choices =
      {};  // Text, Names: the valid values; Quantity: keywords ("auto")

  bool required() const { return fallback.empty(); }
  bool derived() const { return !fallback.empty() && fallback[0] == '='; }
};
inline const std::string kRequired;

struct TableSchema {
  std::string path;    // "domain", "materials.NAME", "fibres", "" (the top level)
  std::string header;  // as written in a case file: "[domain]", "[[fibres]]"
  std::string meaning;
  std::vector<Parameter> keys;
  const Parameter* find(std::string_view key) const;
  std::string key_list() const;  // "lo, hi, periodic"
};

// A family a Text key chooses from is one list of entries, each with its `name` (as written in a
// case file) and `meaning`: StageType, Option (types.hpp), SphereDragEntry (fibrecfd), ...
template <class Entry>
std::vector<std::string> names_of(const std::vector<Entry>& family) {
  std::vector<std::string> names;
  for (const Entry& e : family) names.push_back(e.name);
  return names;
}
// The declaration of a Text key choosing an entry of `family`, by default its first, whose
// meaning is "lead: name (meaning), name (meaning), …" (an entry without a meaning: its name).
template <class Entry>
Parameter choice_key(std::string key, const std::vector<Entry>& family, const std::string& lead) {
  std::string meaning = lead + ": ";
  for (size_t k = 0; k < family.size(); ++k)
    meaning += (k == 0 ? "" : ", ") + family[k].name +
               (family[k].meaning.empty() ? "" : " (" + family[k].meaning + ")");
  return {std::move(key),     Parameter::Type::Text,
          dim::none,          "\"" + family.front().name + "\"",
          std::move(meaning), Parameter::Bound::None,
          names_of(family)};
}

// The nearest of `candidates` to a misspelt `word`, or "" when none is close.
std::string nearest(std::string_view word, const std::vector<std::string>& candidates);

// One table of a case file read against its schema. Errors name file:line, the key and the reason:
//   case.toml:12: key 'fibres.radius': expected a length (m), got "2 GPa" (a pressure)
class Section {
 public:
  // `path` prefixes the keys in messages ("fibres", "materials.pulp"). Unknown keys are errors
  // unless `check_keys` is false (a first look at a key that selects the rest of the schema).
  Section(const toml::table& table, TableSchema schema, std::string path, bool check_keys = true);

  bool has(std::string_view key) const { return table_.contains(key); }
  // The given value, else the declared default; a missing required key is an error.
  double quantity(std::string_view key);
  double quantity(std::string_view key, double derived);         // derived default
  std::optional<double> quantity_or_auto(std::string_view key);  // nullopt: "auto"
  int64_t integer(std::string_view key);
  int small_integer(std::string_view key);  // an integer the program keeps in an int
  bool boolean(std::string_view key);
  std::string text(std::string_view key);
  std::string text(std::string_view key, const std::string& derived);
  // A text key naming a file: relative to the directory of the case file that holds the key,
  // recorded in `resolved` as an absolute path (so the resolved case reads the same file); "" when
  // the value is "".
  std::string file(std::string_view key);
  Vec3 vector(std::string_view key);
  std::vector<Vec3> points(std::string_view key);
  std::vector<int64_t> indices(std::string_view key);
  std::vector<std::string> names(std::string_view key);
  // Sub-tables and arrays of tables (empty when absent and optional). Not recorded.
  const toml::table& table(std::string_view key);
  const toml::array& tables(std::string_view key);
  // The entry of `family` (names_of) that the text value of `key` names, or an error listing them.
  template <class Entry>
  const Entry& choice(std::string_view key, const std::vector<Entry>& family) {
    return family[index_in(key, text(key), names_of(family))];
  }
  // The position of the text value of `key` among `names` (a material's id), or an error listing
  // them.
  size_t position(std::string_view key, const std::vector<std::string>& names);

  // "case.toml:12: key 'fibres.radius'" (the key's line, else the table's).
  std::string where(std::string_view key) const;
  [[noreturn]] void fail(std::string_view key, std::string_view reason) const;

  toml::table resolved;  // every key read, in SI, defaults filled in

 private:
  const Parameter& declared(std::string_view key, Parameter::Type type) const;
  const toml::node& given_or_default(const Parameter& p);
  double to_quantity(const toml::node& n, const Parameter& p, std::string_view key) const;
  Vec3 to_vector(const toml::node& n, const Parameter& p, std::string_view key) const;
  void check_bound(double v, const Parameter& p, std::string_view key) const;
  size_t index_in(std::string_view key, const std::string& value,
                  const std::vector<std::string>& options) const;

  const toml::table& table_;
  TableSchema schema_;
  std::string path_;
  toml::table defaults_;  // parsed declared defaults, kept alive while read
};

// A TOML document with every float written exactly (shortest round-trip form).
std::string to_toml(const toml::table& t);

}  // namespace fibredem
