// The grains as a VTK legacy POLYDATA file (vtk_writer.h): the layout ParaView's reader expects,
// read back, and the checks made before anything is written.
#include "vtk_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "test_files.h"

using namespace rolldem;

namespace {

Grains three_grains() {
  Grains g;
  g.add({0.125, -0.5}, 0.005, {1.0, 1.0});
  g.add({1.0 / 3.0, 0.25}, 0.00725, {1.0, 1.0});
  g.add({-2.0, 1e-9}, 0.0058, {1.0, 1.0});
  g.theta = {0.1, -0.2, 0.3};
  g.omega = {4.0, 5.0, -6.0};
  return g;
}

}  // namespace

TEST(VtkWriter, PointsVerticesAndEveryFieldReadBack) {
  const Grains g = three_grains();
  const std::vector<double> strain = {0.0123456789, 0.02, 0.5};  // 9 digits written
  const std::filesystem::path path =
      testing_support::fresh_test_folder("vtk_writer") / "grains.vtk";
  write_grains_vtk(path, g, {{"effective_strain", &strain}}, "snapshot-1.2mm");

  std::istringstream in(testing_support::file_contents(path));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "# vtk DataFile Version 3.0");
  std::getline(in, line);
  EXPECT_EQ(line, "snapshot-1.2mm");
  std::getline(in, line);
  EXPECT_EQ(line, "ASCII");
  std::getline(in, line);
  EXPECT_EQ(line, "DATASET POLYDATA");
  std::string word, type;
  std::size_t count = 0, size = 0;
  in >> word >> count >> type;
  EXPECT_EQ(word, "POINTS");
  EXPECT_EQ(count, 3u);
  EXPECT_EQ(type, "double");
  for (std::size_t i = 0; i < 3; ++i) {
    double x, y, z;
    in >> x >> y >> z;
    EXPECT_NEAR(x, g.x[i], 1e-9 * std::abs(g.x[i])) << i;  // 10 significant digits
    EXPECT_NEAR(y, g.y[i], 1e-9 * std::abs(g.y[i])) << i;
    EXPECT_EQ(z, 0.0);
  }
  in >> word >> count >> size;
  EXPECT_EQ(word, "VERTICES");
  EXPECT_EQ(count, 3u);
  EXPECT_EQ(size, 6u);  // "1 i" a grain
  for (std::size_t i = 0; i < 3; ++i) {
    std::size_t one, index;
    in >> one >> index;
    EXPECT_EQ(one, 1u);
    EXPECT_EQ(index, i);
  }
  in >> word >> count;
  EXPECT_EQ(word, "POINT_DATA");
  EXPECT_EQ(count, 3u);
  const std::vector<std::pair<std::string, std::vector<double>>> expected = {
      {"radius", {g.r.begin(), g.r.end()}},
      {"theta", {g.theta.begin(), g.theta.end()}},
      {"omega", {g.omega.begin(), g.omega.end()}},
      {"effective_strain", strain}};
  for (const auto& [name, values] : expected) {
    std::string scalars, field, kind, lookup, table;
    int components = 0;
    in >> scalars >> field >> kind >> components >> lookup >> table;
    EXPECT_EQ(scalars, "SCALARS");
    EXPECT_EQ(field, name);
    EXPECT_EQ(kind, "double");
    EXPECT_EQ(components, 1);
    EXPECT_EQ(lookup, "LOOKUP_TABLE");
    EXPECT_EQ(table, "default");
    for (std::size_t i = 0; i < 3; ++i) {
      double v;
      in >> v;
      EXPECT_NEAR(v, values[i], 1e-8 * std::abs(values[i])) << name << " " << i;
    }
  }
  in >> word;
  EXPECT_TRUE(in.eof()) << "nothing after the last field: " << word;
}

TEST(VtkWriter, RefusesAFieldOfTheWrongLengthOrNameAndWritesNothing) {
  const Grains g = three_grains();
  const std::vector<double> short_field = {1.0, 2.0}, long_field = {1.0, 2.0, 3.0, 4.0};
  const std::vector<double> good = {1.0, 2.0, 3.0};
  const std::filesystem::path path =
      testing_support::fresh_test_folder("vtk_writer_bad") / "grains.vtk";
  const auto message = [&](const std::vector<NamedField>& fields, const std::string& title) {
    try {
      write_grains_vtk(path, g, fields, title);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(message({{"rotation", &short_field}}, "t"),
            "VTK field 'rotation' has 2 values for 3 grains");
  EXPECT_EQ(message({{"ok", &good}, {"rotation", &long_field}}, "t"),
            "VTK field 'rotation' has 4 values for 3 grains");
  EXPECT_EQ(message({{"volumetric strain", &good}}, "t"),
            "VTK field name 'volumetric strain' must be non-empty, without spaces");
  EXPECT_EQ(message({{"", &good}}, "t"), "VTK field name '' must be non-empty, without spaces");
  EXPECT_EQ(message({{"ok", &good}}, "two\nlines"),
            "VTK title must be one line of at most 255 characters");
  EXPECT_FALSE(std::filesystem::exists(path));
}
