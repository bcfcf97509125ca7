// A CSV table whose header names each column's quantity and unit, e.g.
// "time [s],kinetic_energy [J/m]". Numbers are written with 17
// significant digits so that a CSV round-trips the double bit for bit (the
// regression and resume tests compare CSVs).
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "solver/core/types.hpp"

namespace granfem::output {

struct CsvColumn {
  std::string quantity;  // e.g. "kinetic_energy"
  std::string unit;      // e.g. "J/m"; "-" for dimensionless
};

class CsvTable {
 public:
  explicit CsvTable(std::vector<CsvColumn> columns) : columns_(std::move(columns)) {}
  // [in] row: one value per column (checked).
  void add_row(const std::vector<Real>& row);
  std::size_t n_rows() const { return rows_.size() / std::max<std::size_t>(1, columns_.size()); }
  const std::vector<CsvColumn>& columns() const { return columns_; }
  Real at(std::size_t row, std::size_t col) const { return rows_[row * columns_.size() + col]; }
  std::string text() const;
  void write(const std::filesystem::path& path) const;  // atomically

 private:
  std::vector<CsvColumn> columns_;
  std::vector<Real> rows_;  // row-major
};

// Reads a CSV written by CsvTable::write (re-rendering plots without
// re-solving). Throws granfem::Error naming the path and line on a bad file.
CsvTable read_csv(const std::filesystem::path& path);

}  // namespace granfem::output
