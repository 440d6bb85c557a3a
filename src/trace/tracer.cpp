// SPDX-License-Identifier: MIT
#include "trace/tracer.h"

#include <cmath>
#include <string>

namespace hexquant::trace {
namespace {

Error fail(const std::string& what, std::vector<int> offending = {}) {
  return make_error(ErrorCode::StageFailed, "trace: " + what, std::move(offending));
}

// Axis along which p and q differ, or -1 if they differ in none or more than one coordinate.
int edge_axis(const Vec3Q& p, const Vec3Q& q) {
  int axis = -1, n = 0;
  for (int c = 0; c < 3; ++c) {
    if (p[c] != q[c]) {
      axis = c;
      ++n;
    }
  }
  return n == 1 ? axis : -1;
}

Rational abs_q(const Rational& x) { return sgn(x) < 0 ? Rational(-x) : x; }

}  // namespace

int filtered_compare(const Rational& x, double xd, const Rational& c, double cd) {
  const double diff = xd - cd;
  const double bound = 0x1p-50 * (std::fabs(xd) + std::fabs(cd)) + 0x1p-1000;
  if (std::isfinite(diff) && std::isfinite(bound)) {
    if (diff > bound) return 1;
    if (diff < -bound) return -1;
  }
  return cmp(x, c);
}

PlaneSide Tracer::plane_side(int t, int a, int b, int k, const Rational& c, double cd) const {
  int s[2], n = 0;
  for (int i = 0; i < 4; ++i) {
    const int v = m_.tet(t)[i];
    if (v == a || v == b) continue;
    s[n++] = filtered_compare(m_.param(t, i)[k], m_.param_d(t, i)[k], c, cd);
  }
  const int sigma = s[0] * s[1];
  if (sigma > 0) return PlaneSide::Outside;
  if (sigma == 0) return PlaneSide::Boundary;
  return PlaneSide::Inside;
}

void Tracer::push(Motorcycle&& mc, bool local) {
  mc.id = next_id_++;
  int slot;
  if (!free_.empty()) {
    slot = free_.back();
    free_.pop_back();
    pool_[slot] = std::move(mc);
  } else {
    slot = static_cast<int>(pool_.size());
    pool_.push_back(std::move(mc));
  }
  const Entry e{&pool_[slot].dist, pool_[slot].id, slot};
  (local ? local_ : global_).push(e);
}

Motorcycle Tracer::pop(Queue& q) {
  const int slot = q.top().slot;
  q.pop();
  Motorcycle mc = std::move(pool_[slot]);
  free_.push_back(slot);
  return mc;
}

bool Tracer::try_spawn(int t, int a, int b, int k) {
  const int la = m_.local(t, a), lb = m_.local(t, b);
  if (la < 0 || lb < 0) return false;
  const Vec3Q& pa = m_.param(t, la);
  const Vec3Q& pb = m_.param(t, lb);
  const int axis = edge_axis(pa, pb);
  if (axis < 0 || axis == k) return false;
  // No wall along the boundary: a boundary face in an x_k plane contains (a, b).
  for (int i = 0; i < 4; ++i) {
    if (m_.adj(t, i) >= 0) continue;
    const Vec3Q& q0 = m_.param(t, (i + 1) % 4);
    if (q0[k] == m_.param(t, (i + 2) % 4)[k] && q0[k] == m_.param(t, (i + 3) % 4)[k]) return false;
  }
  Motorcycle mc;
  mc.tet = t;
  mc.a = a;
  mc.b = b;
  mc.k = k;
  mc.p = 3 - axis - k;
  mc.c = pa[k];
  mc.c_d = m_.param_d(t, la)[k];
  mc.s = pa[mc.p];
  if (plane_side(t, a, b, k, mc.c, mc.c_d) == PlaneSide::Outside) return false;
  mc.dist = 0;
  mc.direct = 0;
  push(std::move(mc), false);
  return true;
}

bool Tracer::edge_alive(int t, int a, int b) const {
  if (m_.special_edge(a, b) != 0 || m_.is_feature_edge(a, b)) return false;
  const bool boundary = m_.ring(t, a, b, scratch_);
  if (boundary) return false;
  // A closed ring: every face around the edge is the exit face of exactly one ring tet, namely
  // the face of tet j shared with tet j + 1.
  int walls = 0;
  const std::size_t n = scratch_.size();
  for (std::size_t j = 0; j < n; ++j) {
    const int x = scratch_[j], y = scratch_[(j + 1) % n];
    for (int i = 0; i < 4; ++i) {
      if (m_.adj(x, i) == y && m_.is_wall(x, i)) ++walls;
    }
  }
  return walls < 2;
}

Result<bool> Tracer::propagate(const Motorcycle& mc, int t, int a, int b, int third) {
  Transition acc;  // chart of t -> chart of the current tet
  bool identity = true;
  bool same_origin = true;
  const int origin = m_.origin(t);
  int cur = t, in_v = third;
  for (int steps = 0; steps < 100000; ++steps) {
    const int li = m_.local(cur, in_v);
    const int nxt = m_.adj(cur, li);
    if (nxt < 0) return fail("front reached the boundary around an interior edge", {a, b});
    if (!m_.identity_transition(cur, li)) {
      acc = identity ? m_.transition(cur, li) : acc.then(m_.transition(cur, li));
      identity = false;
    }
    int out_v = -1;
    for (int i = 0; i < 4; ++i) {
      const int v = m_.tet(cur)[i];
      if (v != a && v != b && v != in_v) out_v = v;
    }
    cur = nxt;
    in_v = out_v;
    if (m_.contains(cur, third)) {
      return fail("front found no continuation around edge " + std::to_string(a) + "-" +
                      std::to_string(b),
                  {a, b});
    }
    same_origin = same_origin && m_.origin(cur) == origin;
    Motorcycle next;
    if (identity) {
      next.k = mc.k;
      next.p = mc.p;
      next.c = mc.c;
      next.s = mc.s;
      next.c_d = mc.c_d;
    } else {
      int sk = 1, sp = 1;
      next.k = acc.rotation.image_of_axis(mc.k, sk);
      next.p = acc.rotation.image_of_axis(mc.p, sp);
      next.c = sk > 0 ? Rational(mc.c + acc.translation[next.k])
                      : Rational(acc.translation[next.k] - mc.c);
      next.s = sp > 0 ? Rational(mc.s + acc.translation[next.p])
                      : Rational(acc.translation[next.p] - mc.s);
      next.c_d = next.c.get_d();
    }
    if (plane_side(cur, a, b, next.k, next.c, next.c_d) == PlaneSide::Outside) continue;
    next.tet = cur;
    next.a = a;
    next.b = b;
    const Rational da = abs_q(m_.param(cur, m_.local(cur, a))[next.p] - next.s);
    const Rational db = abs_q(m_.param(cur, m_.local(cur, b))[next.p] - next.s);
    next.direct = (da + db) / 2;
    next.dist = mc.dist + abs_q(next.direct - mc.direct);
    push(std::move(next), same_origin);
    return true;
  }
  return fail("endless walk around an edge", {a, b});
}

Result<bool> Tracer::trace_one(Motorcycle& mc) {
  if (!m_.alive(mc.tet)) {
    // Stale: resolve to the leaf children of the tet and of the edge (mc.md §4.5).
    std::vector<int> kids;
    m_.leaves(mc.tet, kids);
    std::vector<std::array<int, 2>> edges;
    m_.leaf_edges(mc.a, mc.b, edges);
    std::vector<Motorcycle> copies;
    for (int kid : kids) {
      for (const auto& e : edges) {
        if (!m_.contains(kid, e[0]) || !m_.contains(kid, e[1])) continue;
        if (plane_side(kid, e[0], e[1], mc.k, mc.c, mc.c_d) == PlaneSide::Outside) continue;
        Motorcycle copy = mc;
        copy.tet = kid;
        copy.a = e[0];
        copy.b = e[1];
        copies.push_back(std::move(copy));
      }
    }
    for (Motorcycle& copy : copies) {
      auto r = trace_one(copy);
      if (!r) return r;
    }
    return true;
  }
  const int t = mc.tet;
  int other[2], n = 0;
  for (int i = 0; i < 4; ++i) {
    const int v = m_.tet(t)[i];
    if (v != mc.a && v != mc.b) other[n++] = i;
  }
  if (n != 2) return fail("front edge is not an edge of its tet", {t});
  const int va = m_.tet(t)[other[0]], vd = m_.tet(t)[other[1]];
  const int sa = filtered_compare(m_.param(t, other[0])[mc.k], m_.param_d(t, other[0])[mc.k],
                                  mc.c, mc.c_d);
  const int sd = filtered_compare(m_.param(t, other[1])[mc.k], m_.param_d(t, other[1])[mc.k],
                                  mc.c, mc.c_d);
  if (sa * sd > 0) return true;  // the plane misses this tet (cannot happen for a fresh front)
  if (sa == 0 && sd == 0) {
    return make_error(ErrorCode::StageFailed,
                      "trace: DEGENERATE_CHART: tet " + std::to_string(t) +
                          " is flat in a wall plane",
                      {m_.origin(t)});
  }
  ++traced_;
  int cur, apex, z;  // wall face = face of cur opposite apex, with vertices a, b, z
  if (sa != 0 && sd != 0) {
    const Rational da = m_.param(t, other[0])[mc.k] - mc.c;
    const Rational dd = m_.param(t, other[1])[mc.k] - mc.c;
    const Rational s = da / (da - dd);
    z = m_.split_edge(t, va, vd, s);
    ++edge_splits_;
    cur = m_.child(t, 0);  // the child keeping va
    apex = va;
  } else {
    z = sd == 0 ? vd : va;
    apex = sd == 0 ? va : vd;
    cur = t;
  }
  const int wl = m_.local(cur, apex);
  if (m_.is_wall(cur, wl)) return true;  // burnt (boundary faces are walls): the front dies
  m_.set_wall(cur, wl, mc.dist.get_d());
  new_walls_.push_back({cur, wl});
  for (const auto& e : {std::array<int, 2>{mc.a, z}, std::array<int, 2>{mc.b, z}}) {
    if (!edge_alive(cur, e[0], e[1])) continue;
    const int third = e[0] == mc.a ? mc.b : mc.a;
    auto r = propagate(mc, cur, e[0], e[1], third);
    if (!r) return r;
  }
  return true;
}

Result<bool> Tracer::trace_all() {
  while (!global_.empty()) {
    Motorcycle mc = pop(global_);
    auto r = trace_one(mc);
    if (!r) return r;
    while (!local_.empty()) {
      Motorcycle lc = pop(local_);
      auto rl = trace_one(lc);
      if (!rl) return rl;
    }
  }
  return true;
}

}  // namespace hexquant::trace
