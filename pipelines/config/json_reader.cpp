#include "pipelines/config/json_reader.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

namespace granfem::config {

using nlohmann::json;

std::string format_number(Real v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

bool Bounds::contains(Real v) const {
  if (!std::isfinite(v)) return false;
  if (lo && (lo_open ? !(v > *lo) : !(v >= *lo))) return false;
  if (hi && (hi_open ? !(v < *hi) : !(v <= *hi))) return false;
  return true;
}

std::string Bounds::describe() const {
  if (lo && hi)
    return std::string("in ") + (lo_open ? "(" : "[") + format_number(*lo) + ", " + format_number(*hi) +
           (hi_open ? ")" : "]");
  if (lo) return std::string(lo_open ? "> " : ">= ") + format_number(*lo);
  if (hi) return std::string(hi_open ? "< " : "<= ") + format_number(*hi);
  return "any finite value";
}

Bounds any_value() { return {}; }
Bounds positive() { return {0.0, std::nullopt, true, false}; }
Bounds non_negative() { return {0.0, std::nullopt, false, false}; }
Bounds in_range(Real lo, Real hi) { return {lo, hi, false, false}; }
Bounds in_left_open(Real lo, Real hi) { return {lo, hi, true, false}; }

JsonReader::JsonReader(const json& doc) : node_(&doc) {
  if (!doc.is_object()) throw ConfigError("(document) = " + show(doc) + ": must be a JSON object");
}
JsonReader::JsonReader(KeyTable& table) : docs_(&table) {}
JsonReader::JsonReader(const json* node, std::string pointer, KeyTable* docs)
    : node_(node), pointer_(std::move(pointer)), docs_(docs) {}

std::string JsonReader::escape(std::string_view token) {
  std::string out;
  for (char c : token) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return out;
}

std::string JsonReader::show(const json& v) {
  if (v.is_number()) return format_number(v.get<double>());
  // Strings (paths, keywords) in full up to 200 characters; objects and
  // arrays are cut at 60 so a message never dumps a document
  // (docs/CONVENTIONS.md, Patterns not to repeat).
  std::string s = v.dump();
  const std::size_t limit = v.is_string() ? 200 : 60;
  if (s.size() > limit) s = s.substr(0, limit - 3) + "...";
  return s;
}

bool JsonReader::has(std::string_view key) const { return node_ && node_->is_object() && node_->contains(key); }

const json* JsonReader::raw(std::string_view key) const {
  if (!has(key)) return nullptr;
  return &node_->at(std::string(key));
}

void JsonReader::fail(std::string_view key, std::string_view what) const {
  const json* v = raw(key);
  throw ConfigError(child(key) + (v ? " = " + show(*v) : std::string()) + ": " + std::string(what));
}

void JsonReader::fail_here(std::string_view what) const {
  throw ConfigError((pointer_.empty() ? std::string("(document)") : pointer_) +
                    (node_ ? " = " + show(*node_) : std::string()) + ": " + std::string(what));
}

void JsonReader::document(std::string_view key, std::string type, std::string unit, std::string def,
                          std::string allowed, std::string_view doc) const {
  if (docs_)
    docs_->add({child(key), std::move(type), std::move(unit), std::move(def), std::move(allowed), std::string(doc)});
}

void JsonReader::declare(std::string_view key, KeyDoc row) const {
  note(key);
  if (docs_) {
    row.pointer = child(key);
    docs_->add(std::move(row));
  }
}

JsonReader JsonReader::object(std::string_view key, std::string_view doc) const {
  note(key);
  if (docs_) {
    document(key, "object", "", "", "", doc);
    return JsonReader(nullptr, child(key), docs_);
  }
  const json* v = raw(key);
  if (v && !v->is_object()) fail(key, "must be an object");
  return JsonReader(v, child(key), nullptr);
}

std::vector<JsonReader> JsonReader::objects(std::string_view key, std::string_view doc) const {
  note(key);
  std::vector<JsonReader> out;
  if (docs_) {
    document(key, "array of objects", "", "", "", doc);
    out.push_back(JsonReader(nullptr, child(key) + "/*", docs_));
    return out;
  }
  const json* v = raw(key);
  if (!v) return out;
  if (!v->is_array()) fail(key, "must be an array of objects");
  for (std::size_t i = 0; i < v->size(); ++i) {
    const std::string where = child(key) + "/" + std::to_string(i);
    if (!(*v)[i].is_object()) throw ConfigError(where + " = " + show((*v)[i]) + ": must be an object");
    out.push_back(JsonReader(&(*v)[i], where, nullptr));
  }
  return out;
}

std::vector<std::pair<std::string, JsonReader>> JsonReader::named_objects(std::string_view key,
                                                                          std::string_view doc_name,
                                                                          std::string_view doc) const {
  note(key);
  std::vector<std::pair<std::string, JsonReader>> out;
  if (docs_) {
    document(key, "object of named objects", "", "", "", doc);
    out.emplace_back(std::string(doc_name), JsonReader(nullptr, child(key) + "/" + std::string(doc_name), docs_));
    return out;
  }
  const json* v = raw(key);
  if (!v) return out;
  if (!v->is_object()) fail(key, "must be an object of named objects");
  for (const auto& [name, item] : v->items()) {
    const std::string where = child(key) + "/" + escape(name);
    if (!item.is_object()) throw ConfigError(where + " = " + show(item) + ": must be an object");
    out.emplace_back(name, JsonReader(&item, where, nullptr));
  }
  return out;
}

namespace {
std::string unit_list(Quantity q) {
  std::string s;
  for (const auto& u : unit_symbols(q)) s += (s.empty() ? "" : ", ") + u;
  return s;
}
std::string number_kind(Quantity q) {
  if (q == Quantity::none) return "must be a number [-]";
  return "must be a number [" + std::string(si_symbol(q)) + "] or a string with a " + std::string(quantity_name(q)) +
         " unit (" + unit_list(q) + ")";
}
}  // namespace

Real JsonReader::number_value(const json& v, const std::string& where, Quantity q, Bounds b) const {
  Real x = 0;
  if (v.is_number()) {
    x = v.get<double>();
  } else if (v.is_string() && q != Quantity::none) {
    const auto parsed = parse_quantity(v.get<std::string>(), q);
    if (!parsed) throw ConfigError(where + " = " + show(v) + ": " + number_kind(q));
    x = *parsed;
  } else {
    throw ConfigError(where + " = " + show(v) + ": " + number_kind(q));
  }
  if (!b.contains(x))
    throw ConfigError(where + " = " + format_number(x) + ": must be " + b.describe() + " [" +
                      std::string(si_symbol(q)) + "]");
  return x;
}

void JsonReader::number(std::string_view key, Real& v, Quantity q, Bounds b, std::string_view doc) const {
  note(key);
  if (docs_) {
    document(key, "number", std::string(si_symbol(q)), format_number(v), b.describe(), doc);
    docs_->set_bounds(child(key), b.lo, b.lo_open, b.hi, b.hi_open);  // exact, for the JSON Schema
    return;
  }
  if (const json* j = raw(key)) v = number_value(*j, child(key), q, b);
}

void JsonReader::numbers(std::string_view key, std::vector<Real>& v, Quantity q, Bounds b, std::string_view doc) const {
  note(key);
  if (docs_) {
    std::string def = "[";
    for (std::size_t i = 0; i < v.size(); ++i) def += (i ? ", " : "") + format_number(v[i]);
    document(key, "array of numbers", std::string(si_symbol(q)), def + "]", b.describe(), doc);
    docs_->set_bounds(child(key), b.lo, b.lo_open, b.hi, b.hi_open);
    return;
  }
  const json* j = raw(key);
  if (!j) return;
  if (!j->is_array()) fail(key, "must be an array of numbers");
  v.clear();
  for (std::size_t i = 0; i < j->size(); ++i)
    v.push_back(number_value((*j)[i], child(key) + "/" + std::to_string(i), q, b));
}

namespace {
bool integral(const json& j) {
  if (j.is_number_integer()) return true;
  if (!j.is_number_float()) return false;
  const double d = j.get<double>();
  return std::isfinite(d) && std::floor(d) == d && std::abs(d) < 9e15;
}
}  // namespace

void JsonReader::integer(std::string_view key, std::int64_t& v, Bounds b, std::string_view doc) const {
  note(key);
  if (docs_) {
    document(key, "integer", "", std::to_string(v), b.describe(), doc);
    docs_->set_bounds(child(key), b.lo, b.lo_open, b.hi, b.hi_open);
    return;
  }
  const json* j = raw(key);
  if (!j) return;
  if (!integral(*j)) fail(key, "must be an integer");
  const double d = j->get<double>();
  if (!b.contains(d)) fail(key, "must be " + b.describe());
  v = j->is_number_integer() ? j->get<std::int64_t>() : static_cast<std::int64_t>(d);
}

void JsonReader::integer(std::string_view key, int& v, Bounds b, std::string_view doc) const {
  std::int64_t w = v;
  Bounds bb = b;
  if (!bb.lo) bb.lo = static_cast<Real>(std::numeric_limits<int>::min());
  if (!bb.hi) bb.hi = static_cast<Real>(std::numeric_limits<int>::max());
  integer(key, w, documenting() ? b : bb, doc);
  v = static_cast<int>(w);
}

void JsonReader::integer(std::string_view key, std::uint64_t& v, std::string_view doc) const {
  note(key);
  if (docs_) {
    document(key, "integer", "", std::to_string(v), ">= 0", doc);
    docs_->set_bounds(child(key), 0.0, false, std::nullopt, false);
    return;
  }
  const json* j = raw(key);
  if (!j) return;
  if (!j->is_number_unsigned() || !integral(*j)) fail(key, "must be an integer >= 0");
  v = j->get<std::uint64_t>();
}

void JsonReader::integers(std::string_view key, std::vector<int>& v, Bounds b, std::string_view doc) const {
  note(key);
  if (docs_) {
    std::string def = "[";
    for (std::size_t i = 0; i < v.size(); ++i) def += (i ? ", " : "") + std::to_string(v[i]);
    document(key, "array of integers", "", def + "]", b.describe(), doc);
    docs_->set_bounds(child(key), b.lo, b.lo_open, b.hi, b.hi_open);
    return;
  }
  const json* j = raw(key);
  if (!j) return;
  if (!j->is_array()) fail(key, "must be an array of integers");
  v.clear();
  for (std::size_t i = 0; i < j->size(); ++i) {
    const json& e = (*j)[i];
    const std::string where = child(key) + "/" + std::to_string(i);
    if (!integral(e) || std::abs(e.get<double>()) > 2e9)
      throw ConfigError(where + " = " + show(e) + ": must be an integer");
    if (!b.contains(e.get<double>())) throw ConfigError(where + " = " + show(e) + ": must be " + b.describe());
    v.push_back(static_cast<int>(e.get<double>()));
  }
}

void JsonReader::boolean(std::string_view key, bool& v, std::string_view doc) const {
  note(key);
  if (docs_) {
    document(key, "boolean", "", v ? "true" : "false", "true | false", doc);
    return;
  }
  const json* j = raw(key);
  if (!j) return;
  if (!j->is_boolean()) fail(key, "must be true or false");
  v = j->get<bool>();
}

void JsonReader::string(std::string_view key, std::string& v, std::string_view doc) const {
  note(key);
  if (docs_) {
    document(key, "string", "", json(v).dump(), "", doc);
    return;
  }
  const json* j = raw(key);
  if (!j) return;
  if (!j->is_string()) fail(key, "must be a string");
  v = j->get<std::string>();
}

bool JsonReader::keyword(std::string_view key, std::string& text, const std::vector<std::string>& names,
                         std::string_view doc) const {
  note(key);
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  if (docs_) {
    document(key, "keyword", "", text.empty() ? "" : json(text).dump(), list, doc);
    return false;
  }
  const json* j = raw(key);
  if (!j) return false;
  if (j->is_string())
    for (const auto& n : names)
      if (j->get<std::string>() == n) {
        text = n;
        return true;
      }
  fail(key, "must be one of " + list);
}

void JsonReader::reject_unknown_keys() const {
  if (docs_ || !node_ || !node_->is_object()) return;
  for (const auto& [k, v] : node_->items()) {
    if (declared_->count(k)) continue;
    std::string allowed;
    for (const auto& d : *declared_) allowed += (allowed.empty() ? "" : ", ") + d;
    throw ConfigError(child(k) + " = " + show(v) + ": unknown key (allowed: " + allowed + ")");
  }
}

}  // namespace granfem::config
