#include "pipelines/config/element_table.hpp"

namespace granfem::config {

const std::vector<ElementEntry>& element_table() {
  static const std::vector<ElementEntry> table = {
      {"quad4_1pt", ElementKind::quad4_1pt,
       "4-node quad, one-point integration + Flanagan-Belytschko hourglass control"},
      {"quad4_full", ElementKind::quad4_full, "4-node quad, 2x2 Gauss integration"},
      {"tri3", ElementKind::tri3, "3-node constant-strain triangle"},
  };
  return table;
}

const char* element_keyword(ElementKind kind) {
  for (const auto& e : element_table())
    if (e.kind == kind) return e.keyword;
  return "?";
}

void read_element_kind(const JsonReader& r, std::string_view key, ElementKind& kind) {
  std::vector<std::string> names;
  for (const auto& e : element_table()) names.emplace_back(e.keyword);
  std::string text = element_keyword(kind);
  if (!r.keyword(key, text, names, "element kind (the element registry)")) return;
  for (const auto& e : element_table())
    if (text == e.keyword) kind = e.kind;
}

}  // namespace granfem::config
