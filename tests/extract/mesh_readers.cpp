// SPDX-License-Identifier: MIT
#include "extract/mesh_readers.h"

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace hexquant::test {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

HexMesh read_medit(const std::string& path) {
  std::istringstream in(slurp(path));
  HexMesh m;
  std::string word;
  while (in >> word) {
    if (word == "MeshVersionFormatted" || word == "Dimension") {
      int x;
      in >> x;
    } else if (word == "Vertices") {
      int n;
      in >> n;
      m.vertices.resize(n);
      for (auto& p : m.vertices) {
        int ref;
        in >> p[0] >> p[1] >> p[2] >> ref;
      }
    } else if (word == "Hexahedra") {
      int n;
      in >> n;
      m.hexes.resize(n);
      for (auto& h : m.hexes) {
        for (int& v : h) {
          in >> v;
          --v;  // 1-based
        }
        int ref;
        in >> ref;
      }
    } else if (word == "End") {
      break;
    } else {
      ADD_FAILURE() << path << ": unexpected keyword " << word;
      break;
    }
  }
  EXPECT_FALSE(in.fail()) << path;
  return m;
}

HexMesh read_vtk(const std::string& path) {
  std::istringstream in(slurp(path));
  HexMesh m;
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "# vtk DataFile Version 3.0");
  std::getline(in, line);  // title
  std::getline(in, line);
  EXPECT_EQ(line, "ASCII");
  std::getline(in, line);
  EXPECT_EQ(line, "DATASET UNSTRUCTURED_GRID");
  std::string word, type;
  int n = 0;
  in >> word >> n >> type;
  EXPECT_EQ(word, "POINTS");
  m.vertices.resize(n);
  for (auto& p : m.vertices) in >> p[0] >> p[1] >> p[2];
  int cells = 0, size = 0;
  in >> word >> cells >> size;
  EXPECT_EQ(word, "CELLS");
  EXPECT_EQ(size, 9 * cells);
  m.hexes.resize(cells);
  for (auto& h : m.hexes) {
    int k;
    in >> k;
    EXPECT_EQ(k, 8);
    for (int& v : h) in >> v;
  }
  in >> word >> n;
  EXPECT_EQ(word, "CELL_TYPES");
  EXPECT_EQ(n, cells);
  for (int i = 0; i < n; ++i) {
    int t;
    in >> t;
    EXPECT_EQ(t, 12);  // VTK_HEXAHEDRON
  }
  EXPECT_FALSE(in.fail()) << path;
  return m;
}

HexMesh read_ovm(const std::string& path, bool* inward_ok) {
  std::istringstream in(slurp(path));
  HexMesh m;
  std::string word;
  std::getline(in, word);
  EXPECT_EQ(word, "OVM ASCII");
  int n;
  in >> word >> n;
  EXPECT_EQ(word, "Vertices");
  m.vertices.resize(n);
  for (auto& p : m.vertices) in >> p[0] >> p[1] >> p[2];
  in >> word >> n;
  EXPECT_EQ(word, "Edges");
  std::vector<std::array<int, 2>> edges(n);
  for (auto& e : edges) in >> e[0] >> e[1];
  in >> word >> n;
  EXPECT_EQ(word, "Faces");
  std::vector<std::vector<int>> faces(n);
  for (auto& f : faces) {
    int k;
    in >> k;
    f.resize(k);
    for (int& he : f) in >> he;
  }
  in >> word >> n;
  EXPECT_EQ(word, "Polyhedra");
  if (inward_ok) *inward_ok = true;
  auto source = [&](int he) { return (he & 1) ? edges[he >> 1][1] : edges[he >> 1][0]; };
  // Vertex cycle of half-face hf: half-face 2f+1 runs the opposite half-edges in reverse.
  auto cycle = [&](int hf) {
    const auto& f = faces[hf >> 1];
    std::vector<int> c;
    if (hf & 1) {
      for (auto it = f.rbegin(); it != f.rend(); ++it) c.push_back(source(*it ^ 1));
    } else {
      for (int he : f) c.push_back(source(he));
    }
    return c;
  };
  for (int ci = 0; ci < n; ++ci) {
    int k;
    in >> k;
    EXPECT_EQ(k, 6);
    std::vector<std::vector<int>> hfs(k);
    for (auto& c : hfs) {
      int hf;
      in >> hf;
      c = cycle(hf);
      EXPECT_EQ(c.size(), 4u);
    }
    // Neighbours of each vertex within the cell's faces.
    std::map<int, std::set<int>> adj;
    for (const auto& c : hfs)
      for (std::size_t i = 0; i < c.size(); ++i) {
        adj[c[i]].insert(c[(i + 1) % c.size()]);
        adj[c[(i + 1) % c.size()]].insert(c[i]);
      }
    std::array<int, 8> hex{};
    for (int i = 0; i < 4; ++i) hex[i] = hfs[0][i];
    const std::set<int> bottom(hfs[0].begin(), hfs[0].end());
    for (int i = 0; i < 4; ++i) {
      int up = -1;
      for (int w : adj[hex[i]])
        if (!bottom.count(w)) up = w;
      hex[4 + i] = up;
    }
    m.hexes.push_back(hex);
    if (inward_ok) {
      Vec3d centre{0, 0, 0};
      for (int v : hex) centre += 0.125 * m.vertices[v];
      for (const auto& c : hfs) {
        Vec3d fc{0, 0, 0}, nrm{0, 0, 0};
        for (int v : c) fc += 0.25 * m.vertices[v];
        for (std::size_t i = 0; i < c.size(); ++i)  // Newell normal
          nrm += cross(m.vertices[c[i]] - fc, m.vertices[c[(i + 1) % c.size()]] - fc);
        if (!(dot(nrm, centre - fc) > 0)) *inward_ok = false;
      }
    }
  }
  EXPECT_FALSE(in.fail()) << path;
  return m;
}

}  // namespace hexquant::test
