#include "pipelines/config/config_schema.hpp"

#include <nlohmann/json.hpp>

#include "pipelines/config/run_config.hpp"
#include "pipelines/config/units.hpp"

namespace granfem::config {

namespace {

using nlohmann::json;

// The quantity whose SI symbol is `si` (none for "-" or "").
Quantity quantity_of(const std::string& si) {
  for (Quantity q : {Quantity::length, Quantity::area, Quantity::velocity, Quantity::stress, Quantity::density,
                     Quantity::time, Quantity::frequency, Quantity::force_per_length})
    if (si == si_symbol(q)) return q;
  return Quantity::none;
}

std::string regex_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (std::string("\\^$.|?*+()[]{}").find(c) != std::string::npos) out += '\\';
    out += c;
  }
  return out;
}

// "value unit" as parse_quantity() reads it: a decimal number (leading
// blanks allowed, strtod), optional spaces, one of q's unit symbols, optional
// trailing spaces.
std::string unit_pattern(Quantity q) {
  // Appended piece by piece (GCC 12 warns falsely, -Wrestrict, on
  // "literal" + std::string&& chains).
  std::string p = "^\\s*[+-]?([0-9]+\\.?[0-9]*|\\.[0-9]+)([eE][+-]?[0-9]+)? *(";
  bool first = true;
  for (const auto& u : unit_symbols(q)) {
    if (!first) p += '|';
    p += regex_escape(u);
    first = false;
  }
  p += ") *$";
  return p;
}

void add_bounds(json& s, const KeyDoc& r) {
  if (r.lo) s[r.lo_open ? "exclusiveMinimum" : "minimum"] = *r.lo;
  if (r.hi) s[r.hi_open ? "exclusiveMaximum" : "maximum"] = *r.hi;
}

// A number of the row's unit: SI number (bounded), or a unit string.
json number_schema(const KeyDoc& r) {
  json n = {{"type", "number"}};
  add_bounds(n, r);
  const Quantity q = quantity_of(r.unit);
  if (q == Quantity::none) return n;
  return {{"oneOf", json::array({n, {{"type", "string"}, {"pattern", unit_pattern(q)}}})}};
}

json integer_schema(const KeyDoc& r) {
  json n = {{"type", "integer"}};
  add_bounds(n, r);
  return n;
}

std::vector<std::string> split(const std::string& s, const std::string& sep) {
  std::vector<std::string> out;
  std::size_t a = 0;
  for (;;) {
    const std::size_t b = s.find(sep, a);
    out.push_back(s.substr(a, b == std::string::npos ? std::string::npos : b - a));
    if (b == std::string::npos) return out;
    a = b + sep.size();
  }
}

// The schema of one row's value (its children, if any, are added later).
json value_schema(const KeyDoc& r) {
  const std::string& t = r.type;
  if (t == "string") return {{"type", "string"}};
  if (t == "boolean") return {{"type", "boolean"}};
  if (t == "keyword") {
    if (r.allowed.find('<') != std::string::npos) return {{"type", "string"}};  // a name chosen elsewhere
    return {{"enum", split(r.allowed, ", ")}};
  }
  if (t == "number") return number_schema(r);
  if (t == "integer") return integer_schema(r);
  if (t == "array of numbers") return {{"type", "array"}, {"items", number_schema(r)}};
  if (t == "array of integers") return {{"type", "array"}, {"items", integer_schema(r)}};
  if (t == "array of [x, y]")
    return {{"type", "array"},
            {"minItems", 3},
            {"items", {{"type", "array"}, {"minItems", 2}, {"maxItems", 2}, {"items", number_schema(r)}}}};
  if (t == "array of objects")
    return {{"type", "array"}, {"items", {{"type", "object"}, {"additionalProperties", false}}}};
  if (t == "object of named objects")
    return {{"type", "object"}, {"additionalProperties", {{"type", "object"}, {"additionalProperties", false}}}};
  if (t == "object") return {{"type", "object"}, {"additionalProperties", false}};
  if (t == "object or array")  // /sweep
    return {
        {"oneOf", json::array({{{"$ref", "#/$defs/sweep_axis"}},
                               {{"type", "array"}, {"minItems", 1}, {"items", {{"$ref", "#/$defs/sweep_axis"}}}}})}};
  throw std::logic_error("config schema: key table type \"" + t + "\" of " + r.pointer + " has no schema form");
}

// Description: the doc line, the SI unit (and the unit strings accepted), the
// allowed values as the parser words them.
std::string description(const KeyDoc& r) {
  std::string d = r.doc;
  const Quantity q = quantity_of(r.unit);
  if (q != Quantity::none) {
    std::string units;
    for (const auto& u : unit_symbols(q)) units += (units.empty() ? "" : ", ") + u;
    d += " [" + r.unit + "; a number in SI or a \"value unit\" string: " + units + "]";
  } else if (r.unit == "-") {
    d += " [-]";
  }
  if (!r.allowed.empty() && r.type != "boolean") d += " (allowed: " + r.allowed + ")";
  return d;
}

// The schema node of a pointer's parent chain, created on the way:
// "*" = array items, "<name>" = any key of a named-object map, a token with
// "<" (e.g. "<group>-<group>") = a pattern property, else a property.
json& node_at(json& root, const std::string& pointer) {
  json* n = &root;
  for (const std::string& tok : split(pointer.substr(1), "/")) {
    if (tok == "*")
      n = &(*n)["items"];
    else if (tok == "<name>")
      n = &(*n)["additionalProperties"];
    else if (tok == "<group>-<group>")
      n = &(*n)["patternProperties"]["^[^-]+-.+$"];
    else
      n = &(*n)["properties"][tok];
  }
  return *n;
}

}  // namespace

std::string config_schema_json() {
  json root = {{"$schema", "https://json-schema.org/draft/2020-12/schema"},
               {"title", "granfem run config"},
               {"description",
                "Generated by `build/granfem keys --schema` from the parser's key table (configs/README.md); "
                "do not edit by hand. Physical values are SI numbers or \"value unit\" strings; bounds apply to "
                "the SI number form."},
               {"type", "object"},
               {"additionalProperties", false}};
  root["$defs"]["sweep_axis"] = {
      {"type", "object"},
      {"description", "one sweep axis: the key(s) set to each value in turn; name: the sub-folder prefix"},
      {"additionalProperties", false},
      {"required", json::array({"key", "values"})},
      {"properties",
       {{"key",
         {{"oneOf",
           json::array({{{"type", "string"}, {"pattern", "^/"}},
                        {{"type", "array"}, {"minItems", 1}, {"items", {{"type", "string"}, {"pattern", "^/"}}}}})}}},
        {"values", {{"type", "array"}, {"minItems", 1}}},
        {"name", {{"type", "string"}}}}}};
  const KeyTable table = document_keys();  // a named object: rows() refers into it
  for (const KeyDoc& r : table.rows()) {
    json& n = node_at(root, r.pointer);
    json v = value_schema(r);
    if (r.pointer == "/contact/friction/<group>-<group>") {
      // mu, or a law object (read_run_config.cpp: static, dynamic, decay).
      json mu = number_schema(r);
      json law = {
          {"type", "object"},
          {"additionalProperties", false},
          {"properties",
           {{"static", {{"type", "number"}, {"minimum", 0}, {"description", "static coefficient [-]"}}},
            {"dynamic",
             {{"type", "number"}, {"minimum", 0}, {"description", "dynamic coefficient [-] (default: static)"}}},
            {"decay", {{"type", "number"}, {"minimum", 0}, {"description", "decay with slip speed [s/m]"}}}}}};
      v = {{"oneOf", json::array({mu, law})}};
    }
    // Children may have been placed already (items, properties): merge.
    for (auto& [k, val] : v.items()) {
      if (n.contains(k) && n[k].is_object() && val.is_object())
        n[k].merge_patch(val);
      else if (!n.contains(k))
        n[k] = val;
    }
    n["description"] = description(r);
    if (!r.default_value.empty() && r.default_value.find('<') == std::string::npos) {
      try {
        n["default"] = json::parse(r.default_value);
      } catch (const json::exception&) {
        n["default"] = r.default_value;
      }
    }
  }
  return root.dump(2) + "\n";
}

}  // namespace granfem::config
