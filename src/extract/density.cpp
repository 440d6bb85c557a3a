// SPDX-License-Identifier: MIT
// Sub-integer extraction (paper Sec. 7.2.1) as a plain rescaling of the map: K * phi is an
// integer-grid map whenever phi is one (integer translations stay integer, integer grid lines
// and planes stay on the grid), and its unit cubes are the 1/K-cubes of phi.
#include <stdexcept>

#include "extract/extract.h"

namespace hexquant {

ParamMesh scale_map(const ParamMesh& igm, int density) {
  if (density < 1) throw std::invalid_argument("scale_map: density must be >= 1");
  ParamMesh out = igm;
  if (density == 1) return out;
  const Rational k(density);
  for (Vec3Q& p : out.chart)
    for (int a = 0; a < 3; ++a) p[a] *= k;
  for (std::size_t i = 0; i < out.chart.size(); ++i) out.chart_d[i] = to_double(out.chart[i]);
  for (double& d : out.wall_distance) d *= density;
  return out;
}

}  // namespace hexquant
