// SPDX-License-Identifier: MIT
// VTK legacy polydata of the complex: arcs as polylines, patches as triangles.
#include <cstdio>
#include <sstream>

#include "io/hexex.h"
#include "mc/mc.h"

namespace hexquant {

Result<bool> write_mc_vtk(const std::string& path, const MotorcycleComplex& mc,
                          const ParamMesh& pm) {
  const TetMesh& m = pm.mesh;
  std::ostringstream out;
  out.precision(17);
  out << "# vtk DataFile Version 3.0\nhexquant motorcycle complex: " << mc.n_blocks() << " blocks, "
      << mc.n_patches() << " patches, " << mc.n_arcs() << " arcs, " << mc.n_nodes() << " nodes\n"
      << "ASCII\nDATASET POLYDATA\nPOINTS " << m.n_vertices() << " double\n";
  for (int v = 0; v < m.n_vertices(); ++v) {
    const Vec3d& p = m.position(v);
    out << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
  }
  std::size_t line_size = 0, n_triangles = 0;
  for (const Arc& a : mc.arcs) line_size += a.halfedges.size() + 2;
  for (const Patch& p : mc.patches) n_triangles += p.halffaces.size();
  out << "LINES " << mc.n_arcs() << ' ' << line_size << '\n';
  for (const Arc& a : mc.arcs) {
    out << a.halfedges.size() + 1;
    const int first = a.halfedges[0];
    out << ' ' << m.edge_vertices(first >> 1)[first & 1];
    for (int he : a.halfedges) out << ' ' << m.edge_vertices(he >> 1)[1 - (he & 1)];
    out << '\n';
  }
  out << "POLYGONS " << n_triangles << ' ' << 4 * n_triangles << '\n';
  for (const Patch& p : mc.patches) {
    for (int h : p.halffaces) {
      const auto v = m.halfface_vertices(h);
      out << "3 " << v[0] << ' ' << v[1] << ' ' << v[2] << '\n';
    }
  }
  const std::size_t n_cells = mc.arcs.size() + n_triangles;
  out << "CELL_DATA " << n_cells << "\nSCALARS kind int 1\nLOOKUP_TABLE default\n";
  for (const Arc& a : mc.arcs) out << (a.singular ? 2 : (a.boundary ? 1 : 0)) << '\n';
  for (const Patch& p : mc.patches)
    for (std::size_t i = 0; i < p.halffaces.size(); ++i) out << (p.boundary ? 4 : 3) << '\n';
  out << "SCALARS id int 1\nLOOKUP_TABLE default\n";
  for (int a = 0; a < mc.n_arcs(); ++a) out << a << '\n';
  for (int pi = 0; pi < mc.n_patches(); ++pi)
    for (std::size_t i = 0; i < mc.patches[pi].halffaces.size(); ++i) out << pi << '\n';
  out << "SCALARS block int 1\nLOOKUP_TABLE default\n";
  for (int a = 0; a < mc.n_arcs(); ++a) out << -1 << '\n';
  for (const Patch& p : mc.patches)
    for (std::size_t i = 0; i < p.halffaces.size(); ++i) out << p.blocks[0].idx << '\n';
  return write_file_atomic(path, out.str());
}

}  // namespace hexquant
