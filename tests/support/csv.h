#pragma once
// A CSV file read into cells, for tests that check a result file column by
// column. Every comma separates two cells ("a,b," is three, the last empty).
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "run_command.h"

namespace mearm::testing {

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t Column(const std::string& column) const {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == column) return i;
    }
    ADD_FAILURE() << "no column " << column;
    return header.size();  // out of range: at() throws
  }
  double Num(std::size_t row, const std::string& column) const { return std::stod(Str(row, column)); }
  std::string Str(std::size_t row, const std::string& column) const { return rows.at(row).at(Column(column)); }
};

inline Csv ReadCsv(const std::string& path) {
  Csv csv;
  std::istringstream in(ReadFile(path));
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream l(line);
    while (std::getline(l, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    if (first) {
      csv.header = cells;
      first = false;
    } else {
      csv.rows.push_back(cells);
    }
  }
  return csv;
}

}  // namespace mearm::testing
