// A JSON Schema (draft 2020-12) of the whole run config, generated from the
// same key table the parser declares and configs/README.md lists
// (document_keys(), docs/CONVENTIONS.md, Configs): types, SI units in the descriptions,
// defaults, enums, the exact minimum/maximum the parser enforces, and
// additionalProperties false wherever the parser refuses unknown keys.
// `granfem keys --schema` prints it; configs/schema.json is its output and
// tests/pipelines/test_config_schema.cpp fails when that file is stale.
//
// Special forms, as the parser reads them:
//  - a physical number is a JSON number in SI or a "value unit" string with a
//    unit of its quantity (oneOf; the bounds apply to the number form: a unit
//    string is converted, then checked, by granfem only);
//  - /extends is a path string; /sweep one axis object {key, values, name} or
//    an array of them (key: a JSON pointer or an array of pointers);
//  - /contact/friction/<group>-<group> is mu, or {static, dynamic, decay}.
#pragma once
#include <string>

namespace granfem::config {

// The schema as JSON text (2-space indent, trailing newline).
std::string config_schema_json();

}  // namespace granfem::config
