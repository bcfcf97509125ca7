#include "pipelines/config/key_table.hpp"

namespace granfem::config {
namespace {
// A cell of a Markdown table: '|' would end the cell early.
std::string cell(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|')
      out += "\\|";
    else
      out += c;
  }
  return out;
}
}  // namespace

void KeyTable::add(KeyDoc row) {
  for (const auto& r : rows_)
    if (r.pointer == row.pointer) return;  // a key declared twice (e.g. per array element) is listed once
  rows_.push_back(std::move(row));
}

void KeyTable::set_bounds(const std::string& pointer, std::optional<double> lo, bool lo_open, std::optional<double> hi,
                          bool hi_open) {
  for (auto& r : rows_)
    if (r.pointer == pointer) {
      r.lo = lo;
      r.hi = hi;
      r.lo_open = lo_open;
      r.hi_open = hi_open;
    }
}

std::string KeyTable::markdown() const {
  std::string out =
      "| key (JSON pointer) | type | unit (SI) | default | allowed | description |\n"
      "|---|---|---|---|---|---|\n";
  for (const auto& r : rows_) {
    // Appends piece by piece (GCC 12 warns falsely, -Wrestrict, on
    // "literal" + std::string&& chains).
    out += "| `";
    out += cell(r.pointer);
    out += "` | ";
    out += cell(r.type);
    out += " | ";
    out += cell(r.unit);
    out += " | ";
    if (!r.default_value.empty()) {
      out += '`';
      out += cell(r.default_value);
      out += '`';
    }
    out += " | ";
    out += cell(r.allowed);
    out += " | ";
    out += cell(r.doc);
    out += " |\n";
  }
  return out;
}

}  // namespace granfem::config
