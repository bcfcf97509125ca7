// JsonReader: a view of one JSON object plus the JSON Pointer (RFC 6901) of
// where it is, so that every error names the path, the value and what is
// allowed (docs/CONVENTIONS.md, Configs), e.g.
//   config error: /materials/steel/E = -2.1e+11: must be > 0 [Pa]
//
// The same reader code runs in two modes:
//  - read mode (JsonReader(json)): a declared key that is present is parsed,
//    converted to SI (units.hpp), checked, and stored; absent keys keep the
//    struct's default. reject_unknown_keys() then refuses any key that was
//    not declared (typos are errors, Kratos ValidateAndAssignDefaults).
//  - document mode (JsonReader(KeyTable&)): nothing is read; every declaration
//    adds a row (pointer, type, unit, default = the struct's current value,
//    allowed, doc) to the key table. One list of keys, two uses.
#pragma once
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "pipelines/config/config_error.hpp"
#include "pipelines/config/key_table.hpp"
#include "pipelines/config/units.hpp"
#include "solver/core/types.hpp"

namespace granfem::config {

// An allowed interval of a number; std::nullopt ends are unbounded.
struct Bounds {
  std::optional<Real> lo, hi;
  bool lo_open = false, hi_open = false;
  bool contains(Real v) const;
  std::string describe() const;  // "> 0", ">= 0", "in [0, 1]", "in (0, 1]", "any"
};
Bounds any_value();
Bounds positive();                      // (0, inf)
Bounds non_negative();                  // [0, inf)
Bounds in_range(Real lo, Real hi);      // [lo, hi]
Bounds in_left_open(Real lo, Real hi);  // (lo, hi]

// One keyword of an enumeration (or of a registry table): text and value.
template <class E>
struct Keyword {
  const char* name;
  E value;
};

class JsonReader {
 public:
  // Read mode over a whole document (pointer ""). [in] doc must outlive the reader.
  explicit JsonReader(const nlohmann::json& doc);
  // Document mode: declarations go into `table` (must outlive the reader).
  explicit JsonReader(KeyTable& table);

  const std::string& pointer() const { return pointer_; }
  bool documenting() const { return docs_ != nullptr; }
  bool has(std::string_view key) const;
  // The raw value of a present key (read mode only), or nullptr.
  const nlohmann::json* raw(std::string_view key) const;

  // A nested object (absent = empty: every key inside keeps its default).
  // Refuses a present value that is not an object.
  JsonReader object(std::string_view key, std::string_view doc) const;
  // An array of objects: one reader per element (pointer .../key/i). In
  // document mode: one reader at .../key/* so the element's keys are listed.
  std::vector<JsonReader> objects(std::string_view key, std::string_view doc) const;
  // An object of named objects (e.g. /materials/steel): (name, reader) in key
  // order. Document mode: one entry named `doc_name` (e.g. "<name>").
  std::vector<std::pair<std::string, JsonReader>> named_objects(std::string_view key, std::string_view doc_name,
                                                                std::string_view doc) const;

  // A physical number: a JSON number in SI, or a string "value unit" of q's
  // units; converted to SI and checked against b. [in,out] v: default in, value out.
  void number(std::string_view key, Real& v, Quantity q, Bounds b, std::string_view doc) const;
  // Integers (JSON numbers with no fraction), checked against b.
  void integer(std::string_view key, int& v, Bounds b, std::string_view doc) const;
  void integer(std::string_view key, std::int64_t& v, Bounds b, std::string_view doc) const;
  void integer(std::string_view key, std::uint64_t& v, std::string_view doc) const;
  void boolean(std::string_view key, bool& v, std::string_view doc) const;
  void string(std::string_view key, std::string& v, std::string_view doc) const;
  // A list of physical numbers (each as in number()).
  void numbers(std::string_view key, std::vector<Real>& v, Quantity q, Bounds b, std::string_view doc) const;
  // A list of integers.
  void integers(std::string_view key, std::vector<int>& v, Bounds b, std::string_view doc) const;

  // One keyword of `list`; the error lists the valid ones.
  template <class E, std::size_t N>
  void enum_of(std::string_view key, E& v, const Keyword<E> (&list)[N], std::string_view doc) const {
    std::vector<std::string> names;
    std::string current;
    for (const auto& k : list) {
      names.emplace_back(k.name);
      if (k.value == v) current = k.name;
    }
    std::string text = current;
    if (!keyword(key, text, names, doc)) return;
    for (const auto& k : list)
      if (text == k.name) v = k.value;
  }
  // A keyword out of `names`. [in,out] text: default in, value out. Returns
  // false when the key is absent (or in document mode).
  bool keyword(std::string_view key, std::string& text, const std::vector<std::string>& names,
               std::string_view doc) const;

  // Declares a key whose value is handled by the caller (through raw()), so
  // that reject_unknown_keys() accepts it and the table lists it.
  void declare(std::string_view key, KeyDoc row) const;

  // Every present key that no declaration named is an error listing the allowed keys.
  void reject_unknown_keys() const;

  // Throws ConfigError "<pointer>/<key> = <value>: <what>".
  [[noreturn]] void fail(std::string_view key, std::string_view what) const;
  // Same, for this reader's own object.
  [[noreturn]] void fail_here(std::string_view what) const;

  // JSON Pointer escaping of one reference token (RFC 6901: ~ -> ~0, / -> ~1).
  static std::string escape(std::string_view token);
  // Value as shown in messages: numbers %g, strings quoted, long values cut.
  static std::string show(const nlohmann::json& v);

 private:
  JsonReader(const nlohmann::json* node, std::string pointer, KeyTable* docs);
  std::string child(std::string_view key) const { return pointer_ + "/" + escape(key); }
  void note(std::string_view key) const { declared_->insert(std::string(key)); }
  void document(std::string_view key, std::string type, std::string unit, std::string def, std::string allowed,
                std::string_view doc) const;
  Real number_value(const nlohmann::json& v, const std::string& where, Quantity q, Bounds b) const;

  const nlohmann::json* node_ = nullptr;  // the object read; null when absent or documenting
  std::string pointer_;
  KeyTable* docs_ = nullptr;
  std::shared_ptr<std::set<std::string>> declared_ = std::make_shared<std::set<std::string>>();
};

// %g-style text of a number (messages and the key table's defaults).
std::string format_number(Real v);

}  // namespace granfem::config
