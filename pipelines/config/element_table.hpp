// The element registry's keyword table: the only list of element keywords a
// config may name (docs/CONVENTIONS.md, Registries). Adding a kind = one kernel in solver/elements/
// + one row here.
#pragma once
#include <string>
#include <vector>

#include "pipelines/config/json_reader.hpp"
#include "solver/model/element_block.hpp"

namespace granfem::config {

struct ElementEntry {
  const char* keyword;
  ElementKind kind;
  const char* doc;
};

const std::vector<ElementEntry>& element_table();
// Reads key as an element keyword (unknown keyword: error listing the valid ones).
void read_element_kind(const JsonReader& r, std::string_view key, ElementKind& kind);
const char* element_keyword(ElementKind kind);

}  // namespace granfem::config
