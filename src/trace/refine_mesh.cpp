// SPDX-License-Identifier: MIT
#include "trace/refine_mesh.h"

#include <stdexcept>

#include "core/predicates.h"

namespace hexquant::trace {

RefineMesh::RefineMesh(const ParamMesh& pm, const ParamAnalysis& pa) {
  const TetMesh& m = pm.mesh;
  pos_ = m.positions();
  feature_vertex_.assign(m.n_vertices(), 0);
  if (pm.has_features) {
    for (int v = 0; v < m.n_vertices(); ++v) feature_vertex_[v] = pm.feature_vertex[v];
  }
  const int nt = m.n_tets();
  tv_ = m.tets();
  adj_.resize(nt);
  tr_.assign(nt, {0, 0, 0, 0});
  flags_.assign(nt, {0, 0, 0, 0});
  wdist_.assign(nt, {0, 0, 0, 0});
  chart_ = pm.chart;
  chart_d_ = pm.chart_d;
  slot_.resize(nt);
  for (int t = 0; t < nt; ++t) slot_[t] = t;
  alive_.assign(nt, 1);
  n_alive_ = nt;
  origin_.resize(nt);
  child_begin_.assign(nt, -1);
  child_count_.assign(nt, 0);
  transitions_ = {Transition::identity(), Transition::identity()};
  std::vector<int> face_tr(m.n_faces(), 0);
  for (int f = 0; f < m.n_faces(); ++f) {
    if (m.is_boundary_face(f)) continue;
    const Transition t = pa.transition(2 * f);
    if (t.is_identity()) continue;
    face_tr[f] = static_cast<int>(transitions_.size());
    transitions_.push_back(t);
    transitions_.push_back(t.inverse());
  }
  for (int t = 0; t < nt; ++t) {
    origin_[t] = t;
    for (int i = 0; i < 4; ++i) {
      const int h = m.tet_halfface(t, i), f = h >> 1;
      adj_[t][i] = m.halfface_tet(h ^ 1);
      if (face_tr[f] != 0) tr_[t][i] = face_tr[f] ^ (h & 1);
      if (m.is_boundary_face(f)) flags_[t][i] |= kWall;
      if (pm.has_features && pm.feature_face[f]) flags_[t][i] |= kWall | kFeature;
    }
  }
  for (int e = 0; e < m.n_edges(); ++e) {
    const auto& ev = m.edge_vertices(e);
    if (pa.edges[e].singular) special_[edge_key(ev[0], ev[1])] = pa.edges[e].quarter_turns;
    if (pm.has_features && pm.feature_edge[e]) feature_edges_.insert(edge_key(ev[0], ev[1]));
  }
}

int RefineMesh::twin_local(int t, int i) const {
  const int nb = adj_[t][i];
  for (int j = 0; j < 4; ++j)
    if (adj_[nb][j] == t) return j;
  throw std::logic_error("refine mesh: broken adjacency");
}

void RefineMesh::set_wall(int t, int i, double distance) {
  flags_[t][i] |= kWall;
  wdist_[t][i] = distance;
  const int nb = adj_[t][i];
  if (nb >= 0) {
    const int j = twin_local(t, i);
    flags_[nb][j] |= kWall;
    wdist_[nb][j] = distance;
  }
}

void RefineMesh::clear_wall(int t, int i) {
  flags_[t][i] &= static_cast<std::uint8_t>(~kWall);
  wdist_[t][i] = 0;
  const int nb = adj_[t][i];
  if (nb >= 0) {
    const int j = twin_local(t, i);
    flags_[nb][j] &= static_cast<std::uint8_t>(~kWall);
    wdist_[nb][j] = 0;
  }
}

bool RefineMesh::ring(int t, int a, int b, std::vector<int>& out, int first_out) const {
  out.clear();
  out.push_back(t);
  int others[2], n = 0;
  for (int i = 0; i < 4; ++i)
    if (tv_[t][i] != a && tv_[t][i] != b) others[n++] = tv_[t][i];
  if (first_out < 0 || first_out == others[1]) std::swap(others[0], others[1]);
  if (first_out < 0) first_out = others[1];
  // Leaving through face (a, b, first_out) = the face opposite the other vertex.
  auto walk = [&](int in_v) {
    int cur = t;
    while (true) {
      const int li = local(cur, in_v);
      const int nxt = adj_[cur][li];
      if (nxt < 0) return true;
      if (nxt == t) return false;
      int out_v = -1;
      for (int i = 0; i < 4; ++i) {
        const int v = tv_[cur][i];
        if (v != a && v != b && v != in_v) out_v = v;
      }
      out.push_back(nxt);
      cur = nxt;
      in_v = out_v;
    }
  };
  const int in_v = first_out == others[0] ? others[1] : others[0];
  if (!walk(in_v)) return false;
  walk(first_out);
  return true;
}

int RefineMesh::new_vertex(const Vec3d& p) {
  pos_.push_back(p);
  feature_vertex_.push_back(0);
  return n_vertices() - 1;
}

int RefineMesh::new_tet(const std::array<int, 4>& v, int origin) {
  tv_.push_back(v);
  adj_.push_back({-1, -1, -1, -1});
  tr_.push_back({0, 0, 0, 0});
  flags_.push_back({0, 0, 0, 0});
  wdist_.push_back({0, 0, 0, 0});
  if (!free_slots_.empty()) {
    slot_.push_back(free_slots_.back());
    free_slots_.pop_back();
  } else {
    slot_.push_back(static_cast<int>(chart_.size() / 4));
    chart_.resize(chart_.size() + 4);
    chart_d_.resize(chart_d_.size() + 4);
  }
  alive_.push_back(1);
  origin_.push_back(origin);
  child_begin_.push_back(-1);
  child_count_.push_back(0);
  ++n_alive_;
  return n_tets() - 1;
}

void RefineMesh::kill(int t, int first_child, int n_children) {
  alive_[t] = 0;
  for (int i = 0; i < 4; ++i) chart_[4 * static_cast<std::size_t>(slot_[t]) + i] = Vec3Q();  // frees the limbs
  free_slots_.push_back(slot_[t]);
  slot_[t] = -1;
  child_begin_[t] = first_child;
  child_count_[t] = n_children;
  --n_alive_;
}

// Neighbour nb pointed to old_tet (two tets share at most one face); make it point to new_tet.
void RefineMesh::set_back(int nb, int old_tet, int new_tet) {
  for (int j = 0; j < 4; ++j) {
    if (adj_[nb][j] == old_tet) {
      adj_[nb][j] = new_tet;
      return;
    }
  }
  throw std::logic_error("refine mesh: missing back pointer");
}

void RefineMesh::inherit_edge(int a, int b, int n) {
  const std::uint64_t k = edge_key(a, b);
  split_at_[k] = n;
  const auto it = special_.find(k);
  if (it != special_.end()) {
    const int q = it->second;
    special_[edge_key(a, n)] = q;
    special_[edge_key(n, b)] = q;
  }
  if (feature_edges_.count(k)) {
    feature_edges_.insert(edge_key(a, n));
    feature_edges_.insert(edge_key(n, b));
  }
}

int RefineMesh::split_edge(int t, int a, int b, const Rational& s) {
  if (sgn(s) <= 0 || s >= 1) throw std::logic_error("split_edge: parameter outside (0, 1)");
  std::vector<int> ring_tets;
  ring(t, a, b, ring_tets);
  const double sd = s.get_d();
  const Vec3d& pa = pos_[a];
  const Vec3d& pb = pos_[b];
  const int n = new_vertex({pa[0] + sd * (pb[0] - pa[0]), pa[1] + sd * (pb[1] - pa[1]),
                            pa[2] + sd * (pb[2] - pa[2])});
  const std::size_t r = ring_tets.size();
  std::vector<std::array<int, 2>> kids(r);
  auto kid_of = [&](int x, int which) {
    for (std::size_t q = 0; q < r; ++q)
      if (ring_tets[q] == x) return kids[q][which];
    throw std::logic_error("split_edge: ring neighbour not in ring");
  };
  for (std::size_t q = 0; q < r; ++q) {
    const int x = ring_tets[q];
    const int la = local(x, a), lb = local(x, b);
    Vec3Q np = param(x, lb) - param(x, la);
    np = s * np;
    np += param(x, la);
    const Vec3d nd = to_double(np);
    for (int which = 0; which < 2; ++which) {
      std::array<int, 4> v = tv_[x];
      const int slot = which == 0 ? lb : la;  // child 0 keeps a, child 1 keeps b
      v[slot] = n;
      const int c = new_tet(v, origin_[x]);
      for (int i = 0; i < 4; ++i) {
        set_param(c, i, i == slot ? np : param(x, i), i == slot ? nd : param_d(x, i));
      }
      kids[q][which] = c;
    }
  }
  for (std::size_t q = 0; q < r; ++q) {
    const int x = ring_tets[q];
    const int la = local(x, a), lb = local(x, b);
    for (int which = 0; which < 2; ++which) {
      const int c = kids[q][which];
      const int slot = which == 0 ? lb : la;   // now holds n
      const int kept = which == 0 ? la : lb;   // still holds a (resp. b)
      for (int i = 0; i < 4; ++i) {
        if (i == kept) {
          adj_[c][i] = kids[q][1 - which];
          continue;
        }
        tr_[c][i] = tr_[x][i];
        flags_[c][i] = flags_[x][i];
        wdist_[c][i] = wdist_[x][i];
        const int nb = adj_[x][i];
        if (nb < 0) continue;
        if (i == slot) {
          adj_[c][i] = nb;
          set_back(nb, x, c);
        } else {
          adj_[c][i] = kid_of(nb, which);
        }
      }
    }
    kill(x, kids[q][0], 2);
  }
  inherit_edge(a, b, n);
  return n;
}

int RefineMesh::split_face(int t, int i, const std::array<Rational, 3>& w) {
  const int nb = adj_[t][i];
  const int nb_i = nb >= 0 ? twin_local(t, i) : -1;
  std::array<int, 3> fv;
  for (int k = 0; k < 3; ++k) fv[k] = tv_[t][(i + 1 + k) % 4];
  Vec3d p{0, 0, 0};
  for (int k = 0; k < 3; ++k) {
    const double wd = w[k].get_d();
    for (int c = 0; c < 3; ++c) p[c] += wd * pos_[fv[k]][c];
  }
  const int n = new_vertex(p);
  struct Side {
    int tet, apex_local;
    std::array<int, 3> kids;
  };
  std::vector<Side> sides{{t, i, {}}};
  if (nb >= 0) sides.push_back({nb, nb_i, {}});
  for (Side& sd : sides) {
    Vec3Q np{Rational(0), Rational(0), Rational(0)};
    for (int k = 0; k < 3; ++k) np += w[k] * param(sd.tet, local(sd.tet, fv[k]));
    const Vec3d nd = to_double(np);
    for (int k = 0; k < 3; ++k) {
      const int slot = local(sd.tet, fv[k]);
      std::array<int, 4> v = tv_[sd.tet];
      v[slot] = n;
      const int c = new_tet(v, origin_[sd.tet]);
      for (int j = 0; j < 4; ++j) {
        set_param(c, j, j == slot ? np : param(sd.tet, j), j == slot ? nd : param_d(sd.tet, j));
      }
      sd.kids[k] = c;
    }
  }
  for (std::size_t si = 0; si < sides.size(); ++si) {
    const Side& sd = sides[si];
    const int x = sd.tet;
    for (int k = 0; k < 3; ++k) {
      const int c = sd.kids[k];
      for (int j = 0; j < 4; ++j) {
        const int vj = tv_[x][j];
        if (j == sd.apex_local) {  // sub-face of the split face
          tr_[c][j] = tr_[x][j];
          flags_[c][j] = flags_[x][j];
          wdist_[c][j] = wdist_[x][j];
          adj_[c][j] = sides.size() > 1 ? sides[1 - si].kids[k] : -1;
        } else if (vj == fv[k]) {  // the old outer face opposite fv[k]
          tr_[c][j] = tr_[x][j];
          flags_[c][j] = flags_[x][j];
          wdist_[c][j] = wdist_[x][j];
          const int o = adj_[x][j];
          adj_[c][j] = o;
          if (o >= 0) set_back(o, x, c);
        } else {  // inner face shared with the child that replaced vj
          for (int q = 0; q < 3; ++q)
            if (fv[q] == vj) adj_[c][j] = sd.kids[q];
        }
      }
    }
    kill(x, sd.kids[0], 3);
  }
  return n;
}

int RefineMesh::split_tet(int t, const std::array<Rational, 4>& w) {
  Vec3d p{0, 0, 0};
  Vec3Q np{Rational(0), Rational(0), Rational(0)};
  for (int k = 0; k < 4; ++k) {
    const double wd = w[k].get_d();
    for (int c = 0; c < 3; ++c) p[c] += wd * pos_[tv_[t][k]][c];
    np += w[k] * param(t, k);
  }
  const Vec3d nd = to_double(np);
  const int n = new_vertex(p);
  std::array<int, 4> kids;
  for (int k = 0; k < 4; ++k) {
    std::array<int, 4> v = tv_[t];
    v[k] = n;
    const int c = new_tet(v, origin_[t]);
    for (int j = 0; j < 4; ++j) {
      set_param(c, j, j == k ? np : param(t, j), j == k ? nd : param_d(t, j));
    }
    kids[k] = c;
  }
  for (int k = 0; k < 4; ++k) {
    const int c = kids[k];
    for (int j = 0; j < 4; ++j) {
      if (j != k) {
        adj_[c][j] = kids[j];
        continue;
      }
      tr_[c][j] = tr_[t][j];
      flags_[c][j] = flags_[t][j];
      wdist_[c][j] = wdist_[t][j];
      const int o = adj_[t][j];
      adj_[c][j] = o;
      if (o >= 0) set_back(o, t, c);
    }
  }
  kill(t, kids[0], 4);
  return n;
}

void RefineMesh::leaves(int t, std::vector<int>& out) const {
  if (alive_[t]) {
    out.push_back(t);
    return;
  }
  for (int c = 0; c < child_count_[t]; ++c) leaves(child_begin_[t] + c, out);
}

void RefineMesh::leaf_edges(int a, int b, std::vector<std::array<int, 2>>& out) const {
  const auto it = split_at_.find(edge_key(a, b));
  if (it == split_at_.end()) {
    out.push_back({a, b});
    return;
  }
  leaf_edges(a, it->second, out);
  leaf_edges(it->second, b, out);
}

std::vector<Rational> RefineMesh::volume6_per_origin(int n_input_tets) const {
  std::vector<Rational> vol(n_input_tets, Rational(0));
  for (int t = 0; t < n_tets(); ++t) {
    if (!alive_[t]) continue;
    vol[origin_[t]] += det3(param(t, 0), param(t, 1), param(t, 2), param(t, 3));
  }
  return vol;
}

}  // namespace hexquant::trace
