// Case files with bases: the chain of `base` files read and merged into one document, whose
// nodes keep the file and line they were written at (docs/case_files.md, "Bases").
#include "case/bases.hpp"
#include "fibredem/stages/stage.hpp"
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <sstream>

namespace fibredem {

namespace {

namespace fs = std::filesystem;

// toml++ builds nested tables recursively, and a dotted key or header of ~10⁵ parts overflows
// the stack (its own limit, 256, covers nested arrays and inline tables only). Dotted chains
// outside strings and comments are counted here first: a case nests 3 deep, 64 is refused.
void check_key_depth(std::string_view text, const std::string& file_name) {
  constexpr int kMaxDepth = 64;
  const auto bare = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  };
  int line = 1, dots = 0;
  bool in_chain = false;  // after a key part or a dot of the current chain
  for (size_t k = 0; k < text.size(); ++k) {
    const char c = text[k];
    if (c == '\n') ++line;
    if (c == '#') {  // comment: to the end of the line
      while (k + 1 < text.size() && text[k + 1] != '\n') ++k;
    } else if (c == '"' || c == '\'') {  // a string, single- or multi-line, is one key part
      const std::string_view quote = text.substr(k, text.substr(k, 3) == std::string(3, c) ? 3 : 1);
      size_t end = k + quote.size();
      while (end < text.size() && text.substr(end, quote.size()) != quote) {
        if (text[end] == '\n') ++line;
        end += (c == '"' && text[end] == '\\') ? 2 : 1;
      }
      k = std::min(text.size(), end + quote.size()) - 1;
      in_chain = true;
      continue;
    } else if (c == '.' && in_chain) {
      if (++dots > kMaxDepth)
        throw Error(fmt::format("{}:{}: a dotted key nests deeper than {} tables", file_name, line,
                                kMaxDepth));
      continue;
    } else if (bare(c) || ((c == ' ' || c == '\t') && in_chain)) {
      in_chain = true;
      continue;
    }
    in_chain = false;
    dots = 0;
  }
}

toml::table parse_document(std::string_view text, const std::string& file_name) {
  check_key_depth(text, file_name);
  try {
    return toml::parse(text, std::string_view(file_name));
  } catch (const toml::parse_error& e) {
    throw Error(fmt::format("{}:{}: TOML syntax error: {}", file_name, e.source().begin.line,
                            e.description()));
  }
}

// "base.toml:12: key 'stages.deposit'": where node `n` (of `key`) was written.
[[noreturn]] void fail(const toml::node& n, std::string_view key, std::string_view reason) {
  const toml::source_region& src = n.source();
  throw Error(fmt::format("{}:{}: key '{}': {}", src.path ? *src.path : std::string("case"),
                          src.begin.line, excerpt(std::string(key)), reason));
}

std::string joined(const std::string& at, std::string_view key) {
  return at.empty() ? std::string(key) : fmt::format("{}.{}", at, key);
}

// The entry of `entries` that `part` names: its index, or its name (entry_names).
std::optional<size_t> find_entry(const toml::array& entries, std::string_view part) {
  if (!part.empty() && part.size() < 10 &&
      std::all_of(part.begin(), part.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    const size_t k = std::stoul(std::string(part));
    return k < entries.size() ? std::optional(k) : std::nullopt;
  }
  const std::vector<std::string> names = entry_names(entries);
  const auto it = std::find(names.begin(), names.end(), part);
  if (it == names.end()) return std::nullopt;
  return static_cast<size_t>(it - names.begin());
}

std::string entries_of(const toml::array& entries) {
  std::vector<std::string> shown = entry_names(entries);
  for (size_t k = 0; k < shown.size(); ++k)
    shown[k] = shown[k].empty() ? fmt::format("{}", k) : fmt::format("{} ({})", k, shown[k]);
  return shown.empty() ? std::string("none") : fmt::format("{}", fmt::join(shown, ", "));
}

void merge(toml::table& into, toml::table&& over, const std::string& at);

// A table given for an array: each key names an entry (by index or name); a table merges into
// a table entry, anything else replaces the entry.
void merge_entries(toml::array& into, toml::table&& over, const std::string& at) {
  for (auto&& [key, node] : over) {
    const std::string path = joined(at, key.str());
    const std::optional<size_t> k = find_entry(into, key.str());
    if (!k)
      fail(node, path,
           fmt::format("the base's {} has no entry '{}' (an index or a name); its entries: {}", at,
                       excerpt(std::string(key.str())), entries_of(into)));
    toml::node& entry = *into.get(*k);
    if (node.is_table() && entry.is_table())
      merge(*entry.as_table(), std::move(*node.as_table()), path);
    else
      into.replace(into.cbegin() + static_cast<std::ptrdiff_t>(*k), std::move(node));
  }
}

// `over` merged into `into`: tables key by key, recursively; a table for an array by entry;
// any other value, arrays included, replaces.
void merge(toml::table& into, toml::table&& over, const std::string& at) {
  for (auto&& [key, node] : over) {
    toml::node* old = into.get(key.str());
    if (old && old->is_table() && node.is_table())
      merge(*old->as_table(), std::move(*node.as_table()), joined(at, key.str()));
    else if (old && old->is_array() && node.is_table())
      merge_entries(*old->as_array(), std::move(*node.as_table()), joined(at, key.str()));
    else
      into.insert_or_assign(key, std::move(node));
  }
}

// Deletes from `doc` (the base) each dotted path listed in `remove`.
void remove_paths(toml::table& doc, const toml::node& remove) {
  const toml::array* paths = remove.as_array();
  if (!paths || !(paths->empty() || paths->is_homogeneous<std::string>()))
    fail(remove, "remove",
         "expected a list of dotted paths of the base, e.g. [\"stages.deposit.fluid_velocity\"]");
  for (const toml::node& p : *paths) {
    const std::string& path = p.as_string()->get();
    std::vector<std::string> parts;
    for (size_t begin = 0, end = 0; end != std::string::npos; begin = end + 1) {
      end = path.find('.', begin);
      parts.push_back(path.substr(begin, end == std::string::npos ? end : end - begin));
    }
    toml::node* parent = &doc;
    std::optional<size_t> index;  // of the part in an array parent
    for (size_t k = 0; k < parts.size(); ++k) {
      if (k > 0)
        parent = parent->is_table() ? parent->as_table()->get(parts[k - 1])
                                    : parent->as_array()->get(*index);
      const bool found = parent->is_table() ? parent->as_table()->contains(parts[k])
                         : parent->is_array()
                             ? (index = find_entry(*parent->as_array(), parts[k])).has_value()
                             : false;
      if (!found) {
        std::string at;
        for (size_t j = 0; j < k; ++j) at = joined(at, parts[j]);
        fail(p, "remove",
             fmt::format("\"{}\" names nothing in the base: {} has no '{}'", excerpt(path),
                         at.empty() ? std::string("the top level") : at, excerpt(parts[k])));
      }
    }
    if (parent->is_table())
      parent->as_table()->erase(parts.back());
    else
      parent->as_array()->erase(parent->as_array()->cbegin() + static_cast<std::ptrdiff_t>(*index));
  }
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// `chain`: the files read so far, the case file first.
toml::table compose(std::string_view text, const std::string& file_name,
                    std::vector<std::string>& chain) {
  toml::table doc = parse_document(text, file_name);
  chain.push_back(file_name);
  const toml::node* base = doc.get("base");
  if (!base) {
    if (const toml::node* remove = doc.get("remove"))
      fail(*remove, "remove", "removes keys of a base, and this file gives no base = \"PATH\"");
    return doc;
  }
  if (!base->is_string())
    fail(*base, "base",
         "expected a string: the path of the case file this one extends, relative to this file");
  const std::string path =
      (fs::path(file_name).parent_path() / base->as_string()->get()).lexically_normal().string();
  std::error_code error;
  for (const std::string& earlier : chain)
    if (fs::weakly_canonical(fs::absolute(earlier, error), error) ==
        fs::weakly_canonical(fs::absolute(path, error), error))
      fail(*base, "base",
           fmt::format("the chain of bases comes back to {}: {} → {}", path,
                       fmt::join(chain, " → "), path));
  if (!fs::is_regular_file(path, error) || !std::ifstream(path))  // (a path is at most 4096 bytes)
    fail(*base, "base",
         fmt::format("cannot read the base case file {}",
                     path.size() > 4096 ? excerpt(path) : path));
  toml::table merged = compose(read_text(path), path, chain);
  if (const toml::node* remove = doc.get("remove")) remove_paths(merged, *remove);
  doc.erase("base");
  doc.erase("remove");
  merge(merged, std::move(doc), "");
  return merged;
}

}  // namespace

toml::table compose_case(std::string_view text, const std::string& file_name) {
  std::vector<std::string> chain;
  return compose(text, file_name, chain);
}

}  // namespace fibredem
