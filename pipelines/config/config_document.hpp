// The config as one JSON document, before typing: loading a file (malformed
// JSON named by file, line and column), `extends` (recursive merge), `--set`
// overrides and `sweep` expansion. What comes out is a plain document per run;
// run_config.hpp turns each into typed structs.
//
// Merge rule (documented in configs/README.md): objects merge key by key,
// recursively; arrays and values of the extending file replace the base's.
// `extends` is a path relative to the file that names it, or "granfem:NAME", a
// shipped config (installed_configs.hpp); chains are allowed, cycles are an error.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace granfem::config {

// Loads `path`, resolves `extends` chains, and resolves every "outline_file"
// value relative to the file that contains it (so merged documents stay valid).
// Throws ConfigError: missing file, malformed JSON ("FILE:LINE:COL: malformed
// JSON: ..."), extends cycle.
nlohmann::json load_config(const std::filesystem::path& path);

// Parses JSON text (for tests and --set values). [in] origin names the source
// in messages. Throws ConfigError with line and column on malformed text.
nlohmann::json parse_json_text(const std::string& text, const std::string& origin);

// base <- overlay, by the merge rule above. Returns the merged document.
nlohmann::json merge(const nlohmann::json& base, const nlohmann::json& overlay);

// Applies one "--set a.b.c=value": the value is parsed as JSON when it is
// valid JSON (numbers, true, arrays...), else taken as a string ("1 ms").
// A numeric component indexes an array. Throws ConfigError on a bad form.
void apply_set(nlohmann::json& doc, const std::string& assignment);

// One run of a config: its document (sweep removed) and sub-folder name
// ("" for a config without sweep).
struct RunDocument {
  nlohmann::json doc;
  std::string folder;               // e.g. "mu_grain-grain=0.25"
  std::vector<std::string> labels;  // e.g. {"grain-grain = 0.25"} for legends
};

// Expands "sweep": {"key": "/json/pointer", "values": [...], "name": "..."} or
// an array of such (cartesian product, first entry slowest). "key" may be an
// array of pointers that all take the same value (mu of grain-grain and
// grain-wall together). Without sweep:
// one run, folder "". Throws ConfigError naming /sweep/... on a bad entry.
std::vector<RunDocument> expand_sweep(const nlohmann::json& doc);

}  // namespace granfem::config
