#include "pipelines/output/csv_table.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "pipelines/output/atomic_file.hpp"
#include "solver/core/errors.hpp"

namespace granfem::output {

void CsvTable::add_row(const std::vector<Real>& row) {
  if (row.size() != columns_.size())
    throw Error("CSV row has " + std::to_string(row.size()) + " values for " + std::to_string(columns_.size()) +
                " columns");
  rows_.insert(rows_.end(), row.begin(), row.end());
}

std::string CsvTable::text() const {
  std::string s;
  for (std::size_t c = 0; c < columns_.size(); ++c)
    s += (c ? "," : "") + columns_[c].quantity + " [" + columns_[c].unit + "]";
  s += "\n";
  char buf[40];
  const std::size_t nc = columns_.size();
  for (std::size_t r = 0; r < n_rows(); ++r) {
    for (std::size_t c = 0; c < nc; ++c) {
      std::snprintf(buf, sizeof buf, "%.17g", rows_[r * nc + c]);
      if (c) s += ',';
      s += buf;
    }
    s += '\n';
  }
  return s;
}

CsvTable read_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw Error("cannot read " + path.string());
  std::string line;
  if (!std::getline(in, line)) throw Error(path.string() + ": empty CSV");
  std::vector<CsvColumn> cols;
  std::stringstream hs(line);
  std::string cell;
  while (std::getline(hs, cell, ',')) {
    const auto lb = cell.rfind(" [");
    if (lb == std::string::npos || cell.back() != ']')
      throw Error(path.string() + ": header cell '" + cell + "' has no [unit]");
    cols.push_back({cell.substr(0, lb), cell.substr(lb + 2, cell.size() - lb - 3)});
  }
  CsvTable t(cols);
  int n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    std::vector<Real> row;
    std::stringstream ls(line);
    while (std::getline(ls, cell, ',')) {
      char* end = nullptr;
      row.push_back(std::strtod(cell.c_str(), &end));
      if (end == cell.c_str()) throw Error(path.string() + ":" + std::to_string(n) + ": not a number: " + cell);
    }
    if (row.size() != cols.size()) throw Error(path.string() + ":" + std::to_string(n) + ": wrong number of values");
    t.add_row(row);
  }
  return t;
}

void CsvTable::write(const std::filesystem::path& path) const { write_file_atomic(path, text()); }

}  // namespace granfem::output
