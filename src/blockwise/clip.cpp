// SPDX-License-Identifier: MIT
// Convex polytope clipping by a half-space (Sutherland-Hodgman per face, then the cap polygon
// from the face edges that lie in the plane). All arithmetic is exact.
#include "blockwise/clip.h"

#include <map>
#include <stdexcept>
#include <utility>

#include "core/predicates.h"
#include "mesh/tet_mesh.h"

namespace hexquant::blockwise {

Polytope make_tet(const std::array<Vec3Q, 4>& p) {
  Polytope t;
  t.v.assign(p.begin(), p.end());
  for (const Vec3Q& x : p) t.vd.push_back(to_double(x));
  for (int i = 0; i < 4; ++i) {
    // Vertex i lies on every face except face i.
    t.on_tet_face.push_back(static_cast<std::uint8_t>(0xF & ~(1u << i)));
  }
  for (int i = 0; i < 4; ++i) t.faces.push_back({kTetFace[i][0], kTetFace[i][1], kTetFace[i][2]});
  return t;
}

bool clip(Polytope& p, const Plane& h) {
  const int n = static_cast<int>(p.v.size());
  std::vector<Rational> val(n);  // exact h, computed where an edge crosses the plane
  std::vector<char> has_val(n, 0);
  std::vector<int> sg(n);
  bool any_in = false, any_out = false;
  for (int i = 0; i < n; ++i) {
    sg[i] = h.sign(p.v[i], p.vd[i]);
    any_in = any_in || sg[i] < 0;
    any_out = any_out || sg[i] > 0;
  }
  if (!any_out) return true;
  if (!any_in) return false;
  std::map<std::pair<int, int>, int> cut;  // crossed edge -> new vertex
  auto crossing = [&](int a, int b) {
    const auto key = std::minmax(a, b);
    const auto it = cut.find(key);
    if (it != cut.end()) return it->second;
    // p = a + t (b - a), t = h(a) / (h(a) - h(b)) in (0, 1).
    for (int x : {a, b}) {
      if (!has_val[x]) {
        val[x] = h.eval(p.v[x]);
        has_val[x] = 1;
      }
    }
    const Rational t = val[a] / (val[a] - val[b]);
    Vec3Q x = p.v[b] - p.v[a];
    x = t * x;
    x += p.v[a];
    const int id = static_cast<int>(p.v.size());
    p.vd.push_back(to_double(x));
    p.v.push_back(std::move(x));
    p.on_tet_face.push_back(p.on_tet_face[a] & p.on_tet_face[b]);
    val.push_back(Rational(0));
    has_val.push_back(1);
    sg.push_back(0);
    cut.emplace(key, id);
    return id;
  };
  std::vector<std::vector<int>> faces;
  std::map<int, int> cap_next;  // cap boundary edges, oriented for the cap's outward normal
  for (const auto& f : p.faces) {
    std::vector<int> g;
    const int m = static_cast<int>(f.size());
    for (int i = 0; i < m; ++i) {
      const int a = f[i], b = f[(i + 1) % m];
      if (sg[a] <= 0) g.push_back(a);
      if ((sg[a] < 0 && sg[b] > 0) || (sg[a] > 0 && sg[b] < 0)) g.push_back(crossing(a, b));
    }
    if (g.size() < 3) continue;
    const int k = static_cast<int>(g.size());
    for (int i = 0; i < k; ++i) {
      const int a = g[i], b = g[(i + 1) % k];
      if (sg[a] == 0 && sg[b] == 0) cap_next[b] = a;  // the cap runs the shared edge backwards
    }
    faces.push_back(std::move(g));
  }
  if (cap_next.size() < 3) throw std::logic_error("clip: cap polygon with fewer than 3 edges");
  std::vector<int> cap;
  int cur = cap_next.begin()->first;
  for (std::size_t step = 0; step <= cap_next.size(); ++step) {
    cap.push_back(cur);
    const auto it = cap_next.find(cur);
    if (it == cap_next.end()) throw std::logic_error("clip: open cap polygon");
    cur = it->second;
    if (cur == cap.front()) break;
  }
  if (cap.size() != cap_next.size()) throw std::logic_error("clip: cap is not one cycle");
  faces.push_back(std::move(cap));
  // Drop the vertices outside and renumber.
  std::vector<int> renum(p.v.size(), -1);
  Polytope out;
  for (auto& f : faces) {
    for (int& x : f) {
      if (renum[x] < 0) {
        renum[x] = static_cast<int>(out.v.size());
        out.v.push_back(std::move(p.v[x]));
        out.vd.push_back(p.vd[x]);
        out.on_tet_face.push_back(p.on_tet_face[x]);
      }
      x = renum[x];
    }
  }
  out.faces = std::move(faces);
  p = std::move(out);
  return true;
}

Rational volume6(const Polytope& p) {
  Rational vol(0);
  const Vec3Q& o = p.v[0];
  for (const auto& f : p.faces)
    for (std::size_t i = 1; i + 1 < f.size(); ++i)
      vol += det3(o, p.v[f[0]], p.v[f[i]], p.v[f[i + 1]]);
  return vol;  // faces are counter-clockwise seen from outside: every term is >= 0
}

}  // namespace hexquant::blockwise
