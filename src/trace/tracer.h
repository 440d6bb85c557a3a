// SPDX-License-Identifier: MIT
// Motorcycles (wall fronts), spawning (mc.md §3) and the brush-fire tracer with exact refinement
// (mc.md §4). Internal to the trace stage.
#pragma once

#include <cstdint>
#include <deque>
#include <queue>
#include <vector>

#include "core/error.h"
#include "trace/refine_mesh.h"

namespace hexquant::trace {

/// One wall front inside one tet: the wall plane x_k = c (tet chart) contains the edge (a, b); the
/// front moves along axis p away from the source value s. The tet fixes the side it grows into.
struct Motorcycle {
  int tet = -1, a = -1, b = -1;
  int k = 0, p = 0;
  Rational c, s;
  Rational dist, direct;  // priority (path length along p) and |x_p - s| at the front edge
  double c_d = 0;
  std::uint64_t id = 0;
};

enum class PlaneSide { Outside, Boundary, Inside };

/// Exact sign of x - c, with a double filter: the doubles are mpq_get_d truncations (relative
/// error below 2^-52, plus at most 2^-1074 on underflow), the subtraction adds 2^-53 relative; so
/// |(x~ - c~) - (x - c)| < 2^-50 (|x~| + |c~|) + 2^-1073, and a difference larger than that decides.
int filtered_compare(const Rational& x, double xd, const Rational& c, double cd);

class Tracer {
 public:
  explicit Tracer(RefineMesh& mesh) : m_(mesh) {}

  /// Position of the plane x_k = c relative to tet t, for its edge (a, b) lying in the plane.
  PlaneSide plane_side(int t, int a, int b, int k, const Rational& c, double cd) const;

  /// trySpawn (mc.md §3): pushes a front from edge (a, b) of tet t with iso axis k (tet chart) if
  /// the edge is axis-aligned along another axis, t has no boundary face in an x_k plane, and the
  /// plane is not outside t. Returns true if a front was pushed.
  bool try_spawn(int t, int a, int b, int k);

  /// Fronts from every interior singular edge, every concave boundary edge and every feature
  /// edge; feature vertices get local refinement first so that axis-aligned edges leave them in
  /// every direction. Fails (InvalidInput) for a source edge that is not axis-aligned.
  Result<bool> spawn_sources(const ParamMesh& pm, const ParamAnalysis& pa);

  /// Runs the brush fire until both queues are empty.
  Result<bool> trace_all();

  /// Wall faces (tet, local face) marked since the last clear.
  const std::vector<std::array<int, 2>>& new_walls() const { return new_walls_; }
  void clear_new_walls() { new_walls_.clear(); }

  int traced() const { return traced_; }
  int edge_splits() const { return edge_splits_; }
  int face_splits() const { return face_splits_; }

 private:
  struct Entry {
    const Rational* dist;
    std::uint64_t id;
    int slot;
  };
  struct Later {
    bool operator()(const Entry& x, const Entry& y) const {
      const int c = cmp(*x.dist, *y.dist);
      if (c != 0) return c > 0;
      return x.id > y.id;
    }
  };
  using Queue = std::priority_queue<Entry, std::vector<Entry>, Later>;

  void push(Motorcycle&& mc, bool local);
  Motorcycle pop(Queue& q);
  Result<bool> trace_one(Motorcycle& mc);
  /// alive(e) of mc.md §4.2: not boundary, not singular, not feature, fewer than two wall faces.
  bool edge_alive(int t, int a, int b) const;
  /// Carries the front across edge (a, b) of tet t, away from t's wall face with vertices a, b,
  /// third (the wall face is (a, b, third)).
  Result<bool> propagate(const Motorcycle& mc, int t, int a, int b, int third);
  Result<bool> spawn_feature_vertex(int v, const std::vector<int>& tets_at_v);

  RefineMesh& m_;
  std::deque<Motorcycle> pool_;  // stable addresses: queue entries point at dist
  std::vector<int> free_;
  Queue global_, local_;
  std::uint64_t next_id_ = 0;
  std::vector<std::array<int, 2>> new_walls_;
  int traced_ = 0, edge_splits_ = 0, face_splits_ = 0;
  mutable std::vector<int> scratch_;
};

}  // namespace hexquant::trace
