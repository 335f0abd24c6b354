// An ASCII STL file of a triangle mesh, every coordinate written exactly (17 digits), for the
// tests that read meshes back from files.
#pragma once
#include "fibredem/types.hpp"
#include <array>
#include <fstream>
#include <string>
#include <vector>

namespace fibredem::testing {

inline void write_ascii_stl(const std::string& path, const std::vector<Vec3>& vertices,
                            const std::vector<std::array<int32_t, 3>>& faces) {
  std::ofstream out(path);
  out.precision(17);
  out << "solid test\n";
  for (const auto& f : faces) {
    out << " facet normal 0 0 1\n  outer loop\n";
    for (int32_t v : f)
      out << "   vertex " << vertices[v].x() << " " << vertices[v].y() << " " << vertices[v].z()
          << "\n";
    out << "  endloop\n endfacet\n";
  }
  out << "endsolid test\n";
}

}  // namespace fibredem::testing
