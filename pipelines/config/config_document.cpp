#include "pipelines/config/config_document.hpp"

#include <fstream>
#include <set>
#include <sstream>

#include "pipelines/config/config_error.hpp"
#include "pipelines/config/installed_configs.hpp"
#include "pipelines/config/json_reader.hpp"

namespace granfem::config {

using nlohmann::json;
namespace fs = std::filesystem;

json parse_json_text(const std::string& text, const std::string& origin) {
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    // e.byte is the 1-based offset of the offending character; count lines
    // and columns ourselves so the message is FILE:LINE:COL like a compiler's.
    std::size_t line = 1, col = 1;
    const std::size_t upto = e.byte == 0 ? 0 : std::min<std::size_t>(e.byte - 1, text.size());
    for (std::size_t i = 0; i < upto; ++i) {
      if (text[i] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    // nlohmann's text after "parse error at line L, column C: " is the useful part.
    std::string what = e.what();
    const auto p = what.find(": syntax error");
    if (p != std::string::npos) what = what.substr(p + 2);
    throw ConfigError(origin + ":" + std::to_string(line) + ":" + std::to_string(col) + ": malformed JSON: " + what);
  }
}

namespace {

json read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path.string() + ": cannot open config file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_json_text(ss.str(), path.string());
}

// "outline_file" values become paths relative to the current directory
// (resolved against the folder of the file that states them).
void resolve_outline_files(json& j, const fs::path& dir) {
  if (j.is_object()) {
    for (auto& [k, v] : j.items()) {
      if (k == "outline_file" && v.is_string()) {
        const fs::path p(v.get<std::string>());
        if (p.is_relative()) v = (dir / p).lexically_normal().string();
      } else {
        resolve_outline_files(v, dir);
      }
    }
  } else if (j.is_array()) {
    for (auto& v : j) resolve_outline_files(v, dir);
  }
}

// fs::exists without its exception: a name the system refuses to look up
// (longer than NAME_MAX, a loop of links) is a ConfigError naming `where`,
// the path and the system's reason, never filesystem_error's bare text.
bool file_exists(const fs::path& p, const std::string& where) {
  std::error_code ec;
  const bool found = fs::exists(p, ec);
  if (ec) throw ConfigError(where + ": cannot look up " + p.string() + " (" + ec.message() + ")");
  return found;
}

json load_recursive(const fs::path& path, std::set<std::string>& chain) {
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(path, ec);
  const std::string key = ec ? path.lexically_normal().string() : canonical.string();
  if (chain.count(key)) throw ConfigError(path.string() + ": extends cycle");
  chain.insert(key);
  json doc = read_file(path);
  if (!doc.is_object()) throw ConfigError(path.string() + ": a config must be a JSON object");
  resolve_outline_files(doc, path.parent_path());
  if (doc.contains("extends")) {
    const json ext = doc["extends"];
    if (!ext.is_string())
      throw ConfigError("/extends = " + JsonReader::show(ext) + ": must be a path (string) relative to " +
                        path.string());
    doc.erase("extends");
    const std::string name = ext.get<std::string>();
    const fs::path base = resolve_extends(name, path.parent_path());
    if (!file_exists(base, "/extends = " + JsonReader::show(ext)))
      throw ConfigError("/extends = " + JsonReader::show(ext) + ": file not found (" +
                        base.lexically_normal().string() + ")" +
                        (name.rfind(kInstalledConfigPrefix, 0) == 0
                             ? "; shipped configs are in PREFIX/share/granfem/configs (PREFIX: the folder"
                               " above granfem's bin/), or in $GRANFEM_CONFIG_DIR"
                             : ""));
    doc = merge(load_recursive(base, chain), doc);
  }
  chain.erase(key);
  return doc;
}

}  // namespace

json load_config(const fs::path& path) {
  if (!file_exists(path, path.string())) throw ConfigError(path.string() + ": config file not found");
  std::set<std::string> chain;
  return load_recursive(path, chain);
}

json merge(const json& base, const json& overlay) {
  if (!base.is_object() || !overlay.is_object()) return overlay;
  json out = base;
  for (const auto& [k, v] : overlay.items()) {
    if (out.contains(k) && out[k].is_object() && v.is_object())
      out[k] = merge(out[k], v);
    else
      out[k] = v;
  }
  return out;
}

void apply_set(json& doc, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) throw ConfigError("--set " + assignment + ": must be key.path=value");
  const std::string path = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  json value;
  try {
    value = json::parse(text);
  } catch (const json::parse_error&) {
    value = text;  // "1 ms", "viridis": plain strings need no JSON quotes
  }
  std::string pointer;
  std::size_t start = 0;
  while (start <= path.size()) {
    const auto dot = path.find('.', start);
    const std::string token = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (token.empty()) throw ConfigError("--set " + assignment + ": empty key in '" + path + "'");
    pointer += '/';  // (two appends: GCC 12 warns falsely on "/" + std::string&&)
    pointer += JsonReader::escape(token);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  try {
    doc[json::json_pointer(pointer)] = value;
  } catch (const json::exception& e) {
    throw ConfigError("--set " + assignment + ": cannot set " + pointer + " (" + e.what() + ")");
  }
}

namespace {

struct SweepAxis {
  std::vector<std::string> pointers;  // every pointer gets the same value
  std::string name;
  std::vector<json> values;
};

std::string value_text(const json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number()) return format_number(v.get<double>());
  return v.dump();
}

std::string safe_folder(const std::string& s) {
  std::string out;
  for (char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                    c == '-' || c == '_' || c == '=';
    out += ok ? c : '_';
  }
  return out;
}

SweepAxis read_axis(const json& j, const std::string& where) {
  if (!j.is_object())
    throw ConfigError(where + " = " + JsonReader::show(j) + ": must be an object with key and values");
  SweepAxis a;
  for (const auto& [k, v] : j.items())
    if (k != "key" && k != "values" && k != "name")
      throw ConfigError(where + "/" + k + " = " + JsonReader::show(v) + ": unknown key (allowed: key, name, values)");
  auto bad_key = [&]() {
    throw ConfigError(where + "/key" + (j.contains("key") ? " = " + JsonReader::show(j["key"]) : "") +
                      ": must be a JSON pointer such as \"/contact/friction/grain-grain\", or an array of them");
  };
  auto is_pointer = [](const json& k) {
    return k.is_string() && !k.get<std::string>().empty() && k.get<std::string>()[0] == '/';
  };
  if (!j.contains("key")) bad_key();
  if (j["key"].is_array()) {
    for (const auto& k : j["key"]) {
      if (!is_pointer(k)) bad_key();
      a.pointers.push_back(k.get<std::string>());
    }
    if (a.pointers.empty()) bad_key();
  } else {
    if (!is_pointer(j["key"])) bad_key();
    a.pointers.push_back(j["key"].get<std::string>());
  }
  if (!j.contains("values") || !j["values"].is_array() || j["values"].empty())
    throw ConfigError(where + "/values" + (j.contains("values") ? " = " + JsonReader::show(j["values"]) : "") +
                      ": must be a non-empty array");
  for (const auto& v : j["values"]) a.values.push_back(v);
  a.name = a.pointers.front().substr(a.pointers.front().rfind('/') + 1);
  if (j.contains("name")) {
    if (!j["name"].is_string())
      throw ConfigError(where + "/name = " + JsonReader::show(j["name"]) + ": must be a string");
    a.name = j["name"].get<std::string>();
  }
  return a;
}

}  // namespace

std::vector<RunDocument> expand_sweep(const json& doc) {
  if (!doc.contains("sweep")) return {RunDocument{doc, "", {}}};
  const json& s = doc["sweep"];
  std::vector<SweepAxis> axes;
  if (s.is_array()) {
    for (std::size_t i = 0; i < s.size(); ++i) axes.push_back(read_axis(s[i], "/sweep/" + std::to_string(i)));
  } else {
    axes.push_back(read_axis(s, "/sweep"));
  }
  if (axes.empty()) throw ConfigError("/sweep = []: must name at least one key");
  json base = doc;
  base.erase("sweep");
  std::vector<RunDocument> runs = {RunDocument{base, "", {}}};
  for (const auto& a : axes) {
    std::vector<RunDocument> next;
    for (const auto& r : runs)
      for (const auto& v : a.values) {
        RunDocument d = r;
        for (const auto& p : a.pointers) {
          try {
            d.doc[json::json_pointer(p)] = v;
          } catch (const json::exception& e) {
            throw ConfigError("/sweep key " + p + ": cannot be set (" + e.what() + ")");
          }
        }
        const std::string part = safe_folder(a.name + "=" + value_text(v));
        d.folder = d.folder.empty() ? part : d.folder + "_" + part;
        d.labels.push_back(a.name + " = " + value_text(v));
        next.push_back(std::move(d));
      }
    runs = std::move(next);
  }
  return runs;
}

}  // namespace granfem::config
