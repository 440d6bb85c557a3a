// SPDX-License-Identifier: MIT
// Hex mesh writers (formats.md §2): MEDIT .mesh, VTK legacy .vtk, OpenVolumeMesh ASCII .ovm.
// HexMesh corners are in VTK order, which is also MEDIT's (and HexaLab's) order, so .mesh and
// .vtk write them unchanged; .ovm stores cells as half-faces whose normals point into the cell.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <stdexcept>
#include <unordered_map>

#include "io/hex_mesh_io.h"
#include "io/hexex.h"

namespace hexquant {
namespace {

void put(std::string& s, double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);  // shortest round-trip form
  s.append(buf, r.ptr);
}
void put(std::string& s, long long x) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  s.append(buf, r.ptr);
}
void put_point(std::string& s, const Vec3d& p) {
  put(s, p[0]);
  s += ' ';
  put(s, p[1]);
  s += ' ';
  put(s, p[2]);
}

std::string medit(const HexMesh& m, const std::vector<HexCellField>& fields) {
  const std::vector<int>* refs = fields.empty() ? nullptr : &fields.front().values;
  std::string s = "MeshVersionFormatted 2\nDimension 3\nVertices\n";
  put(s, static_cast<long long>(m.n_vertices()));
  s += '\n';
  for (const Vec3d& p : m.vertices) {
    put_point(s, p);
    s += " 0\n";
  }
  s += "Hexahedra\n";
  put(s, static_cast<long long>(m.n_hexes()));
  s += '\n';
  for (int h = 0; h < m.n_hexes(); ++h) {
    for (int v : m.hexes[h]) {
      put(s, static_cast<long long>(v) + 1);
      s += ' ';
    }
    put(s, refs ? static_cast<long long>((*refs)[h]) : 0LL);
    s += '\n';
  }
  s += "End\n";
  return s;
}

std::string vtk(const HexMesh& m, const std::vector<HexCellField>& fields) {
  std::string s =
      "# vtk DataFile Version 3.0\nhexquant hex mesh\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS ";
  put(s, static_cast<long long>(m.n_vertices()));
  s += " double\n";
  for (const Vec3d& p : m.vertices) {
    put_point(s, p);
    s += '\n';
  }
  s += "CELLS ";
  put(s, static_cast<long long>(m.n_hexes()));
  s += ' ';
  put(s, 9LL * m.n_hexes());
  s += '\n';
  for (const auto& h : m.hexes) {
    s += '8';
    for (int v : h) {
      s += ' ';
      put(s, static_cast<long long>(v));
    }
    s += '\n';
  }
  s += "CELL_TYPES ";
  put(s, static_cast<long long>(m.n_hexes()));
  s += '\n';
  for (int h = 0; h < m.n_hexes(); ++h) s += "12\n";
  if (!fields.empty()) {
    s += "CELL_DATA ";
    put(s, static_cast<long long>(m.n_hexes()));
    s += '\n';
  }
  for (const HexCellField& f : fields) {
    s += "SCALARS " + f.name + " int 1\nLOOKUP_TABLE default\n";
    for (int v : f.values) {
      put(s, static_cast<long long>(v));
      s += '\n';
    }
  }
  return s;
}

// The six faces of a hex (HexMesh order) as cycles whose right-hand normal points into the cell,
// in the order -w, +w, -u, +u, -v, +v of the local cube. The -w face (0,1,2,3) comes first: a
// reader that takes the first half-face as corners 0-1-2-3 gets the hex's own corner order back
// whenever the face's stored cycle starts at the hex's corner 0.
constexpr int kInwardQuad[6][4] = {{0, 1, 2, 3}, {4, 7, 6, 5}, {0, 3, 7, 4},
                                   {1, 5, 6, 2}, {0, 4, 5, 1}, {3, 2, 6, 7}};

struct QuadKeyHash {
  std::size_t operator()(const std::array<int, 4>& k) const {
    std::uint64_t h = 1469598103934665603ull;
    for (int v : k) h = (h ^ static_cast<std::uint32_t>(v)) * 1099511628211ull;
    return static_cast<std::size_t>(h);
  }
};

std::string ovm(const HexMesh& m) {
  std::vector<std::array<int, 2>> edges;
  std::unordered_map<std::uint64_t, int> edge_id;
  std::vector<std::array<int, 4>> faces;  // halfedge indices of half-face 2f
  std::vector<std::array<int, 4>> face_cycle;
  std::unordered_map<std::array<int, 4>, int, QuadKeyHash> face_id;
  std::vector<std::array<int, 6>> cells;
  auto halfedge = [&](int a, int b) {
    const std::uint64_t key = (static_cast<std::uint64_t>(std::min(a, b)) << 32) |
                              static_cast<std::uint32_t>(std::max(a, b));
    auto [it, inserted] = edge_id.try_emplace(key, static_cast<int>(edges.size()));
    if (inserted) edges.push_back({a, b});
    return 2 * it->second + (edges[it->second][0] == a ? 0 : 1);
  };
  for (const auto& h : m.hexes) {
    std::array<int, 6> cell{};
    for (int f = 0; f < 6; ++f) {
      std::array<int, 4> cyc;
      for (int i = 0; i < 4; ++i) cyc[i] = h[kInwardQuad[f][i]];
      std::array<int, 4> key = cyc;
      std::sort(key.begin(), key.end());
      auto [it, inserted] = face_id.try_emplace(key, static_cast<int>(faces.size()));
      if (inserted) {
        std::array<int, 4> he;
        for (int i = 0; i < 4; ++i) he[i] = halfedge(cyc[i], cyc[(i + 1) % 4]);
        faces.push_back(he);
        face_cycle.push_back(cyc);
        cell[f] = 2 * it->second;
      } else {
        // Same orientation as stored (a rotation of the stored cycle) -> half-face 0.
        const auto& st = face_cycle[it->second];
        bool same = false;
        for (int r = 0; r < 4 && !same; ++r) {
          same = true;
          for (int i = 0; i < 4 && same; ++i) same = st[(i + r) % 4] == cyc[i];
        }
        cell[f] = 2 * it->second + (same ? 0 : 1);
      }
    }
    cells.push_back(cell);
  }
  std::string s = "OVM ASCII\nVertices\n";
  put(s, static_cast<long long>(m.n_vertices()));
  s += '\n';
  for (const Vec3d& p : m.vertices) {
    put_point(s, p);
    s += '\n';
  }
  s += "Edges\n";
  put(s, static_cast<long long>(edges.size()));
  s += '\n';
  for (const auto& e : edges) {
    put(s, static_cast<long long>(e[0]));
    s += ' ';
    put(s, static_cast<long long>(e[1]));
    s += '\n';
  }
  s += "Faces\n";
  put(s, static_cast<long long>(faces.size()));
  s += '\n';
  for (const auto& f : faces) {
    s += '4';
    for (int he : f) {
      s += ' ';
      put(s, static_cast<long long>(he));
    }
    s += '\n';
  }
  s += "Polyhedra\n";
  put(s, static_cast<long long>(cells.size()));
  s += '\n';
  for (const auto& c : cells) {
    s += '6';
    for (int hf : c) {
      s += ' ';
      put(s, static_cast<long long>(hf));
    }
    s += '\n';
  }
  return s;
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         std::equal(suffix.rbegin(), suffix.rend(), s.rbegin(), [](char a, char b) {
           return std::tolower(static_cast<unsigned char>(b)) == a;
         });
}

}  // namespace

const char* to_string(HexFormat format) {
  switch (format) {
    case HexFormat::Medit:
      return "mesh";
    case HexFormat::Vtk:
      return "vtk";
    case HexFormat::Ovm:
      return "ovm";
  }
  return "?";
}

Result<HexFormat> hex_format_for(const std::string& path) {
  if (ends_with(path, ".mesh")) return HexFormat::Medit;
  if (ends_with(path, ".vtk")) return HexFormat::Vtk;
  if (ends_with(path, ".ovm")) return HexFormat::Ovm;
  return make_error(ErrorCode::Usage, path + ": unknown hex mesh format (use .mesh, .vtk or .ovm)");
}

std::string format_hex_mesh(const HexMesh& m, HexFormat format,
                            const std::vector<HexCellField>& fields) {
  for (const HexCellField& f : fields) {
    if (f.values.size() != m.hexes.size())
      throw std::invalid_argument("format_hex_mesh: field '" + f.name + "' has " +
                                  std::to_string(f.values.size()) + " values for " +
                                  std::to_string(m.hexes.size()) + " hexes");
  }
  switch (format) {
    case HexFormat::Medit:
      return medit(m, fields);
    case HexFormat::Vtk:
      return vtk(m, fields);
    case HexFormat::Ovm:
      return ovm(m);
  }
  return {};
}

Result<bool> write_hex_mesh(const std::string& path, const HexMesh& m,
                            const std::vector<HexCellField>& fields) {
  auto fmt = hex_format_for(path);
  if (!fmt) return fmt.error();
  return write_file_atomic(path, format_hex_mesh(m, *fmt, fields));
}

}  // namespace hexquant
