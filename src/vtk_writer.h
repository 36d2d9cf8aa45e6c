// Grains as a VTK legacy POLYDATA file (points with per-grain fields) for ParaView: use the
// "radius" field with a Glyph filter (sphere, scale by scalar) to see the disks.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "grains.h"

namespace rolldem {

using NamedField = std::pair<std::string, const std::vector<double>*>;

// Writes atomically. Each field must have one value per grain and a name without spaces (the
// legacy format's rule), and the title must be one line; else std::invalid_argument naming the
// field or the title, before anything is written.
void write_grains_vtk(const std::filesystem::path& path, const Grains& grains,
                      const std::vector<NamedField>& fields, const std::string& title);

}  // namespace rolldem
