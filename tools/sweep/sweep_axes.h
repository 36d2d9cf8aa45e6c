// What a sweep varies: `--set KEY=VALUES`, a list (rolling=none,A,B,C) or a range
// (mu_s=0.3:0.7:5, start:stop:count with both ends), and the cartesian product of the axes.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace rolldem {

struct SweepAxis {
  std::string key;                  // a configuration key (config_file.h): k_s for --k-s
  std::vector<std::string> values;  // as passed to the flag
};

// One run: a value for every axis, in the axes' order.
using SweepPoint = std::vector<std::pair<std::string, std::string>>;

// Throws std::invalid_argument naming the --set and what is allowed: keys of lower-case
// letters, digits and '_'; values of letters, digits and . + - _ (they name the run folders),
// none repeated; a range's ends finite numbers and its count an integer >= 2.
SweepAxis parse_axis(const std::string& text);

// Every combination, the first axis varying slowest. Throws std::invalid_argument when a key
// is set twice.
std::vector<SweepPoint> cartesian_product(const std::vector<SweepAxis>& axes);

}  // namespace rolldem
