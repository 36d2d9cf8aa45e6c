#include "run_files.h"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

namespace rolldem {

namespace {

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
  return cells;
}

}  // namespace

std::map<std::string, std::vector<double>> read_columns(const std::filesystem::path& path,
                                                        const std::vector<std::string>& names) {
  std::map<std::string, std::vector<double>> columns;
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) return columns;
  const std::vector<std::string> header = split_csv_line(line);
  std::vector<std::pair<std::size_t, std::vector<double>*>> wanted;
  for (const std::string& name : names) {
    const auto at = std::find(header.begin(), header.end(), name);
    if (at != header.end()) wanted.emplace_back(at - header.begin(), &columns[name]);
  }
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = split_csv_line(line);
    for (auto& [index, column] : wanted)
      column->push_back(index < cells.size() ? std::strtod(cells[index].c_str(), nullptr)
                                             : std::numeric_limits<double>::quiet_NaN());
  }
  return columns;
}

std::map<double, std::filesystem::path> snapshot_files(const std::filesystem::path& folder) {
  std::map<double, std::filesystem::path> out;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("snapshot-", 0) != 0 || entry.path().extension() != ".csv") continue;
    out[std::strtod(name.c_str() + 9, nullptr) * 1e-3] = entry.path();
  }
  return out;
}

}  // namespace rolldem
