// SPDX-License-Identifier: MIT
// Internals of the generators: Kuhn tetrahedralization of parametric cells, a portable seeded
// random generator, and the common finishing steps (jitter, walls, scramble, exact checks).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "generate/generate.h"

namespace hexquant::gen {

/// splitmix64: fully specified, so every platform draws the same numbers from a seed (the
/// std:: distributions are implementation-defined).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  /// Uniform integer in [lo, hi] (the modulo bias is below 2^-40 for the small ranges used).
  int uniform(int lo, int hi) {
    return lo + static_cast<int>(next() % static_cast<std::uint64_t>(hi - lo + 1));
  }
  /// Uniform double in [-1, 1).
  double symmetric() { return static_cast<double>(next() >> 11) * 0x1.0p-52 - 1.0; }

 private:
  std::uint64_t state_;
};

/// Collects vertices and tets; cells are split into the 6 Kuhn tets around their main diagonal
/// (corner 0 -> corner 7). Every cell face is split along its min -> max diagonal, so the result is
/// conforming wherever neighbouring cells agree on that diagonal of their common face (always on
/// one grid; across the prism's sectors because both charts increase outwards and upwards).
struct MeshBuilder {
  std::vector<Vec3d> positions;
  std::vector<Tet> tets;
  std::vector<Vec3Q> chart;

  int add_vertex(const Vec3d& p) {
    positions.push_back(p);
    return static_cast<int>(positions.size()) - 1;
  }
  /// Corner c of the cell has bit 0 = +u, bit 1 = +v, bit 2 = +w in the cell's chart;
  /// `vertex[c]` is its vertex and `param[c]` its parameter. The cell must be a positively
  /// oriented axis-aligned box in its chart.
  void add_cell(const std::array<int, 8>& vertex, const std::array<Vec3Q, 8>& param);
};

/// p / q, canonical (mpq_class(p, q) is not, and GMP arithmetic requires canonical operands).
inline Rational frac(long p, long q) {
  Rational r(p, q);
  r.canonicalize();
  return r;
}

/// Parameters of a cell [lo, lo + size] (corner bits as in add_cell).
std::array<Vec3Q, 8> cell_params(const Vec3Q& lo, const Vec3Q& size);

/// Finishing steps shared by all shapes. `is_wall(param0, param1, param2)` decides from the
/// construction chart whether an interior face is a wall (boundary faces always are).
struct Finish {
  const GenerateOptions& options;
  std::function<bool(const Vec3Q&, const Vec3Q&, const Vec3Q&)> is_wall;
};

/// Builds the ParamMesh, applies jitter, walls and scramble, and checks every tet exactly.
Result<GeneratedShape> finish(MeshBuilder&& builder, ExpectedStructure expected, std::string name,
                              const Finish& finish);

// Shapes (internal entry points of generate()).
Result<GeneratedShape> make_box(const GenerateOptions& o);
Result<GeneratedShape> make_polycube(const GenerateOptions& o);
Result<GeneratedShape> make_prism(const GenerateOptions& o);
Result<GeneratedShape> make_ring(const GenerateOptions& o);

}  // namespace hexquant::gen
