// A table a stage records as it runs (stress–strain, energies by mode, cluster counts), written
// to its HDF5 file as /curve with one 1-D dataset per column plus scalar attributes.
#pragma once
#include <string>
#include <utility>
#include <vector>

namespace fibredem {

struct Curve {
  std::vector<std::pair<std::string, std::vector<double>>> columns;
  std::vector<std::pair<std::string, double>> attributes;

  // Appends one row: the values in the order of `names` (columns are created on the first row).
  void add_row(const std::vector<std::pair<std::string, double>>& row) {
    if (columns.empty())
      for (const auto& [name, v] : row) columns.push_back({name, {}});
    for (size_t k = 0; k < row.size(); ++k) columns[k].second.push_back(row[k].second);
  }
  const std::vector<double>& column(const std::string& name) const {
    for (const auto& c : columns)
      if (c.first == name) return c.second;
    static const std::vector<double> none;
    return none;
  }
  size_t rows() const { return columns.empty() ? 0 : columns.front().second.size(); }
};

}  // namespace fibredem
