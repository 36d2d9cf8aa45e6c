#include "vtk_writer.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "atomic_file.h"

namespace rolldem {

void write_grains_vtk(const std::filesystem::path& path, const Grains& g,
                      const std::vector<NamedField>& fields, const std::string& title) {
  if (title.find('\n') != std::string::npos || title.size() > 255)
    throw std::invalid_argument("VTK title must be one line of at most 255 characters");
  for (const auto& [name, values] : fields) {
    if (name.empty() ||
        std::any_of(name.begin(), name.end(), [](unsigned char c) { return std::isspace(c) != 0; }))
      throw std::invalid_argument("VTK field name '" + name +
                                  "' must be non-empty, without spaces");
    if (values == nullptr || values->size() != g.size())
      throw std::invalid_argument("VTK field '" + name + "' has " +
                                  std::to_string(values ? values->size() : 0) + " values for " +
                                  std::to_string(g.size()) + " grains");
  }
  std::string out;
  out.reserve(64 * g.size() * (2 + fields.size()));
  char line[128];
  out += "# vtk DataFile Version 3.0\n" + title + "\nASCII\nDATASET POLYDATA\n";
  std::snprintf(line, sizeof line, "POINTS %zu double\n", g.size());
  out += line;
  for (std::size_t i = 0; i < g.size(); ++i) {
    std::snprintf(line, sizeof line, "%.10g %.10g 0\n", g.x[i], g.y[i]);
    out += line;
  }
  std::snprintf(line, sizeof line, "VERTICES %zu %zu\n", g.size(), 2 * g.size());
  out += line;
  for (std::size_t i = 0; i < g.size(); ++i) {
    std::snprintf(line, sizeof line, "1 %zu\n", i);
    out += line;
  }
  std::snprintf(line, sizeof line, "POINT_DATA %zu\n", g.size());
  out += line;
  auto scalar = [&](const std::string& name, auto value) {
    out += "SCALARS " + name + " double 1\nLOOKUP_TABLE default\n";
    for (std::size_t i = 0; i < g.size(); ++i) {
      std::snprintf(line, sizeof line, "%.9g\n", value(i));
      out += line;
    }
  };
  scalar("radius", [&](std::size_t i) { return g.r[i]; });
  scalar("theta", [&](std::size_t i) { return g.theta[i]; });
  scalar("omega", [&](std::size_t i) { return g.omega[i]; });
  for (const auto& [name, values] : fields) scalar(name, [&](std::size_t i) { return (*values)[i]; });
  write_file_atomically(path, out);
}

}  // namespace rolldem
