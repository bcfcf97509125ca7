// configs/schema.json (a JSON Schema, draft 2020-12) is generated from the
// parser's key table (`granfem keys --schema`); this test fails when the file
// is stale, checks every shipped config against it, and checks that the
// schema refuses what the parser refuses (unknown keys, a keyword not in the
// enum, a number below the parser's bound, a string in a wrong unit) and
// accepts the special forms (unit strings, sweep, extends, friction laws).
//
// No external validator is installed: a small one below implements the
// keywords the generated schema uses (type, enum, properties,
// additionalProperties, patternProperties, items, oneOf, $ref into $defs,
// minimum/maximum and their exclusive forms, pattern, minItems/maxItems,
// required). Any other keyword in the schema fails the test, so the
// validator cannot silently ignore a constraint.
// Regenerate: build/granfem keys --schema > configs/schema.json
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "pipelines/config/config_schema.hpp"

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

json schema() { return json::parse(granfem::config::config_schema_json()); }

// Errors of `v` at `where` against schema `s` (root: for $ref).
class MiniValidator {
 public:
  explicit MiniValidator(json root) : root_(std::move(root)) {}

  std::vector<std::string> validate(const json& v) {
    errors_.clear();
    check(v, root_, "");
    return errors_;
  }

 private:
  static bool has_type(const json& v, const std::string& t) {
    if (t == "object") return v.is_object();
    if (t == "array") return v.is_array();
    if (t == "string") return v.is_string();
    if (t == "boolean") return v.is_boolean();
    if (t == "number") return v.is_number();
    // 2020-12: an integer is any number with a zero fractional part.
    if (t == "integer")
      return v.is_number_integer() || (v.is_number_float() && v.get<double>() == std::floor(v.get<double>()));
    return false;
  }

  bool passes(const json& v, const json& s) {
    std::vector<std::string> saved;
    saved.swap(errors_);
    check(v, s, "");
    const bool ok = errors_.empty();
    errors_.swap(saved);
    return ok;
  }

  void fail(const std::string& where, const std::string& what) { errors_.push_back(where + ": " + what); }

  void check(const json& v, const json& s, const std::string& where) {
    static const std::set<std::string> known = {"$schema",
                                                "$defs",
                                                "title",
                                                "description",
                                                "default",
                                                "type",
                                                "enum",
                                                "properties",
                                                "additionalProperties",
                                                "patternProperties",
                                                "items",
                                                "oneOf",
                                                "$ref",
                                                "minimum",
                                                "maximum",
                                                "exclusiveMinimum",
                                                "exclusiveMaximum",
                                                "pattern",
                                                "minItems",
                                                "maxItems",
                                                "required"};
    for (const auto& [k, unused] : s.items())
      if (!known.count(k)) fail(where, "schema keyword " + k + " is not implemented by the test's validator");
    if (s.contains("$ref")) {
      const std::string ref = s["$ref"];
      ASSERT_EQ(ref.rfind("#/$defs/", 0), 0u) << ref;
      check(v, root_["$defs"][ref.substr(8)], where);
    }
    if (s.contains("type") && !has_type(v, s["type"])) {
      fail(where, "is not of type " + s["type"].get<std::string>() + ": " + v.dump());
      return;
    }
    if (s.contains("enum")) {
      bool found = false;
      for (const auto& e : s["enum"]) found |= e == v;
      if (!found) fail(where, v.dump() + " is not one of " + s["enum"].dump());
    }
    if (s.contains("oneOf")) {
      int n = 0;
      for (const auto& b : s["oneOf"]) n += passes(v, b);
      if (n != 1) fail(where, v.dump() + " matches " + std::to_string(n) + " of the oneOf forms, not exactly one");
    }
    if (v.is_number()) {
      const double x = v.get<double>();
      if (s.contains("minimum") && !(x >= s["minimum"].get<double>())) fail(where, "below minimum");
      if (s.contains("maximum") && !(x <= s["maximum"].get<double>())) fail(where, "above maximum");
      if (s.contains("exclusiveMinimum") && !(x > s["exclusiveMinimum"].get<double>()))
        fail(where, "<= exclusiveMinimum");
      if (s.contains("exclusiveMaximum") && !(x < s["exclusiveMaximum"].get<double>()))
        fail(where, ">= exclusiveMaximum");
    }
    if (v.is_string() && s.contains("pattern") &&
        !std::regex_search(v.get<std::string>(), std::regex(s["pattern"].get<std::string>(), std::regex::ECMAScript)))
      fail(where, v.dump() + " does not match " + s["pattern"].get<std::string>());
    if (v.is_array()) {
      if (s.contains("minItems") && v.size() < s["minItems"].get<std::size_t>()) fail(where, "too few items");
      if (s.contains("maxItems") && v.size() > s["maxItems"].get<std::size_t>()) fail(where, "too many items");
      if (s.contains("items"))
        for (std::size_t i = 0; i < v.size(); ++i) check(v[i], s["items"], where + "/" + std::to_string(i));
    }
    if (v.is_object()) {
      if (s.contains("required"))
        for (const auto& k : s["required"])
          if (!v.contains(k.get<std::string>())) fail(where, "misses required key " + k.get<std::string>());
      for (const auto& [k, child] : v.items()) {
        const std::string at = where + "/" + k;
        bool matched = false;
        if (s.contains("properties") && s["properties"].contains(k)) {
          matched = true;
          check(child, s["properties"][k], at);
        }
        if (s.contains("patternProperties"))
          for (const auto& [pat, ps] : s["patternProperties"].items())
            if (std::regex_search(k, std::regex(pat, std::regex::ECMAScript))) {
              matched = true;
              check(child, ps, at);
            }
        if (matched || !s.contains("additionalProperties")) continue;
        const json& ap = s["additionalProperties"];
        if (ap.is_boolean()) {
          if (!ap.get<bool>()) fail(at, "unknown key");
        } else {
          check(child, ap, at);
        }
      }
    }
  }

  json root_;
  std::vector<std::string> errors_;
};

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& e : v) s += e + "\n";
  return s;
}

}  // namespace

TEST(ConfigSchema, ConfigsSchemaJsonIsCurrent) {
  std::ifstream in(std::string(GRANFEM_SOURCE_DIR) + "/configs/schema.json");
  ASSERT_TRUE(in) << "configs/schema.json missing: build/granfem keys --schema > configs/schema.json";
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_TRUE(ss.str() == granfem::config::config_schema_json())
      << "configs/schema.json is stale: build/granfem keys --schema > configs/schema.json";
}

TEST(ConfigSchema, IsDraft202012WithStrictObjectsAndTheParsersBounds) {
  const json s = schema();
  EXPECT_EQ(s["$schema"], "https://json-schema.org/draft/2020-12/schema");
  EXPECT_EQ(s["additionalProperties"], false);
  const json& p = s["properties"];
  // A physical number: SI number with the parser's exact bound, or a unit string.
  const json& e = p["materials"]["additionalProperties"]["properties"]["E"];
  ASSERT_TRUE(e.contains("oneOf")) << e.dump();
  EXPECT_EQ(e["oneOf"][0]["exclusiveMinimum"], 0.0);
  EXPECT_NE(e["description"].get<std::string>().find("Pa"), std::string::npos);
  EXPECT_EQ(e["default"], 2.1e11);
  // The exact bound, not the 6-digit text of the Markdown table (pi/2).
  const json& angle = p["scene"]["properties"]["grains"]["items"]["properties"]["diamond_angle"];
  EXPECT_EQ(angle["exclusiveMinimum"], 0.0);
  EXPECT_EQ(angle["maximum"].get<double>(), std::acos(-1.0) / 2);
  // Enums from the keyword tables.
  const json& shape = p["scene"]["properties"]["grains"]["items"]["properties"]["shape"];
  EXPECT_NE(std::find(shape["enum"].begin(), shape["enum"].end(), "diamond"), shape["enum"].end());
  EXPECT_EQ(p["solver"]["additionalProperties"], false);
}

TEST(ConfigSchema, EveryShippedConfigUsesOnlyKeysTheSchemaKnows) {
  MiniValidator val(schema());
  int n = 0;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(GRANFEM_SOURCE_DIR) / "configs")) {
    if (e.path().extension() != ".json" || e.path().filename() == "schema.json") continue;
    std::ifstream in(e.path());
    const json doc = json::parse(in);
    const auto errors = val.validate(doc);
    EXPECT_TRUE(errors.empty()) << e.path() << ":\n" << joined(errors);
    ++n;
  }
  EXPECT_GT(n, 3) << "no shipped configs found: the test proves nothing";
  // The test data's configs too (they use the special forms).
  std::ifstream tiny(std::string(GRANFEM_TEST_DATA_DIR) + "/pipelines/tiny.json");
  EXPECT_TRUE(val.validate(json::parse(tiny)).empty());
}

TEST(ConfigSchema, RefusesWhatTheParserRefusesAndAcceptsTheSpecialForms) {
  MiniValidator val(schema());
  auto errors = [&](const char* text) { return val.validate(json::parse(text)); };
  // Accepted: unit strings, a sweep (one axis, and an array with a pointer
  // list), extends, a friction law object, a number for a unit key.
  EXPECT_TRUE(errors(R"({"extends": "_paper_base.json", "scene": {"cell": {"length": "12 in", "gap": 0.04318},
      "grain_area": "0.07 in^2"}, "materials": {"steel": {"E": "210 GPa", "rho": "7850 kg/m^3"}},
      "solver": {"t_end": "1 ms"}, "contact": {"friction": {"grain-grain": 0.25, "grain-wall":
      {"static": 0.3, "dynamic": 0.2, "decay": 0.1}}},
      "sweep": {"key": "/contact/friction/grain-grain", "values": [0, 0.25]}})")
                  .empty());
  EXPECT_TRUE(
      errors(R"({"sweep": [{"key": ["/solver/t_end", "/outputs/vtu/every"], "values": ["1 ms"], "name": "t"}]})")
          .empty());
  // Refused, each with the pointer named.
  auto refused_at = [&](const char* text, const std::string& where) {
    const auto e = errors(text);
    bool found = false;
    for (const auto& m : e) found |= m.rfind(where + ":", 0) == 0;
    EXPECT_TRUE(found) << text << " -> " << joined(e);
  };
  refused_at(R"({"solver": {"t_endd": 1}})", "/solver/t_endd");                             // unknown key
  refused_at(R"({"scene": {"grains": [{"shape": "hexagon"}]}})", "/scene/grains/0/shape");  // not in the enum
  refused_at(R"({"materials": {"steel": {"E": -1}}})", "/materials/steel/E");               // > 0
  refused_at(R"({"solver": {"t_end": "12 in"}})", "/solver/t_end");                         // a length for a time
  refused_at(R"({"contact": {"damping_ratio": "0.5"}})", "/contact/damping_ratio");  // dimensionless: number only
  refused_at(R"({"contact": {"friction": {"grain-grain": {"mu": 1}}}})", "/contact/friction/grain-grain");
  refused_at(R"({"sweep": {"values": [1]}})", "/sweep");       // key required
  refused_at(R"({"render": {"width": 8}})", "/render/width");  // in [16, 8192]
}
