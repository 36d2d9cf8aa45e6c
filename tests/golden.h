// Golden regressions: a short run's numbers compared with a stored reference in tests/data/,
// regenerated after an intended change of the numbers with
//   ROLLDEM_REGENERATE_GOLDEN=1 build/bin/rolldem_tests --gtest_filter='*Golden*'
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "atomic_file.h"

// Compares `values` with tests/data/NAME to `tolerance` relative (scale at least 1e-12), or
// rewrites the file (and skips) when ROLLDEM_REGENERATE_GOLDEN is set.
inline void expect_matches_golden(const std::vector<double>& values, const std::string& name,
                                  double tolerance) {
  const std::string path = std::string(ROLLDEM_TEST_DATA) + "/" + name;
  if (std::getenv("ROLLDEM_REGENERATE_GOLDEN")) {
    std::ostringstream out;
    out.precision(17);
    for (double v : values) out << v << "\n";
    rolldem::write_file_atomically(path, out.str());
    GTEST_SKIP() << "regenerated " << path;
  }
  std::ifstream in(path);
  ASSERT_TRUE(in) << "missing " << path << " (regenerate with ROLLDEM_REGENERATE_GOLDEN=1)";
  std::vector<double> reference;
  for (double v; in >> v;) reference.push_back(v);
  ASSERT_EQ(reference.size(), values.size());
  std::size_t worst = 0;
  double worst_error = 0.0;
  for (std::size_t k = 0; k < values.size(); ++k) {
    const double scale = std::max(std::abs(reference[k]), 1e-12);
    const double error = std::abs(values[k] - reference[k]) / scale;
    if (error > worst_error) {
      worst_error = error;
      worst = k;
    }
  }
  EXPECT_LE(worst_error, tolerance) << "value " << worst << ": " << values[worst] << " vs "
                                    << reference[worst];
}
