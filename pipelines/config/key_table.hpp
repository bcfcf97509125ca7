// The key table: every config key with its type, unit, default, allowed values
// and doc string. It is not written by hand: the same reader functions that
// parse a config run once in "document" mode (JsonReader(KeyTable&)) and
// declare each key into this table (deal.II add_parameter + generated .prm
// listing, docs/CONVENTIONS.md, Configs). `granfem keys` prints it; configs/README.md is its
// output and a test checks that the file is current.
#pragma once
#include <optional>
#include <string>
#include <vector>

namespace granfem::config {

struct KeyDoc {
  std::string pointer;        // JSON pointer; "*" stands for an array index, <name> for a map key
  std::string type;           // "number", "integer", "boolean", "string", "enum", "array", "object"
  std::string unit;           // SI unit of the parsed value ("-" dimensionless, "" not physical)
  std::string default_value;  // as JSON text ("" = no default / required)
  std::string allowed;        // e.g. "> 0", "[0, 1]", "round | diamond"
  std::string doc;            // one line
  // The exact interval the parser enforces on a number or integer (each item of
  // an array of them), for the JSON Schema's minimum/maximum (`allowed` above
  // rounds the ends to 6 digits). nullopt ends are unbounded.
  std::optional<double> lo{}, hi{};
  bool lo_open = false, hi_open = false;
};

class KeyTable {
 public:
  void add(KeyDoc row);
  const std::vector<KeyDoc>& rows() const { return rows_; }
  // Sets the exact bounds of the row `pointer` (no-op when there is none).
  void set_bounds(const std::string& pointer, std::optional<double> lo, bool lo_open, std::optional<double> hi,
                  bool hi_open);
  // Markdown table, one row per key, in declaration order.
  std::string markdown() const;

 private:
  std::vector<KeyDoc> rows_;
};

}  // namespace granfem::config
