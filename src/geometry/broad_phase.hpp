#pragma once
// Private: the broad phase of barrier contact (Incremental Potential Contact). Finds the candidate
// point-triangle and edge-edge pairs whose axis-aligned boxes overlap, each box the box of the
// primitive's points at the start (x0) and the end (x1) of a sweep, grown by `inflation` on every
// side. Two primitives closer than d (at any instant of a linear sweep) have overlapping boxes for
// inflation = d / 2; for a barrier of support d̂ pass inflation = d̂ / 2 (or more, to reuse the
// pairs over several line-search trials).
//
// BroadPhase runs Embree 3's rtcCollide on scenes of user geometries (one scene per primitive kind
// and side, so that only vertex-face, face-vertex and edge-edge pairs are ever reported); the
// boxes are uploaded as float relative to a centre kept in double and rounded outward, so Embree
// reports a superset of the overlapping pairs, and every reported pair is then tested again on the
// exact double boxes. The output therefore equals brute_force_candidates() exactly: the same
// pairs, sorted lexicographically, without duplicates, whatever the number of threads.
// Embree stays in broad_phase.cpp (pimpl).

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <utility>
#include <vector>

#include "balloon/geometry/tri_mesh.hpp"

namespace balloon::detail {

/// One side's primitives: its vertices (points), its edges and its faces (triangles). Nothing is
/// copied; the pointed-to arrays must live for the duration of the call only.
struct ContactMesh {
  /// #V by 3: positions at the start of the sweep. Required; every coordinate finite.
  const Vertices* x0 = nullptr;
  /// #V by 3 or nullptr: positions at the end of the sweep (nullptr: static, the same as x0).
  const Vertices* x1 = nullptr;
  /// #F by 3 vertex indices, or nullptr (no faces: a point set, or a wire of edges).
  const Faces* F = nullptr;
  /// #E by 2 vertex indices of the unique undirected edges (TriMesh::edges()), or nullptr: no
  /// edge-edge pairs for this side.
  const Edges* E = nullptr;
};

/// Candidate pairs, each vector sorted lexicographically and without duplicates.
struct CandidatePairs {
  /// (vertex of A, face of B).
  std::vector<std::pair<int, int>> vertex_face;
  /// (face of A, vertex of B). Always empty in self mode (vertex_face has every pair there).
  std::vector<std::pair<int, int>> face_vertex;
  /// (edge of A, edge of B). In self mode each unordered pair once, as (lower, higher) index.
  std::vector<std::pair<int, int>> edge_edge;

  void clear() {
    vertex_face.clear();
    face_vertex.clear();
    edge_edge.clear();
  }
  std::size_t size() const { return vertex_face.size() + face_vertex.size() + edge_edge.size(); }
};

/// Counters of the Embree work done so far (for tests and benchmarks).
struct BroadPhaseStats {
  long builds = 0;    // scenes (re)created and built from scratch: a primitive count changed
  long refits = 0;    // scenes refitted: same counts, boxes changed
  long reused = 0;    // scenes reused as they were: every uploaded box unchanged
  long collides = 0;  // rtcCollide calls
  long reported = 0;  // pairs rtcCollide reported, before the exact double box test
  long brute = 0;     // calls answered by the brute force (below the size threshold)
};

/// Keeps one Embree device and six scenes (vertices, edges and faces of side A and of side B)
/// between calls. A scene is built the first time and whenever its primitive count changes; when
/// only positions change it is refitted (RTC_BUILD_QUALITY_REFIT), and when its boxes are
/// unchanged (a static collider) it is reused without a commit. Self mode uses side A's scenes, so
/// an envelope's self_candidates() and its candidates() against a collider share them.
///
/// Not thread-safe: one BroadPhase per thread of callers. Internally Embree's builds and
/// rtcCollide run on TBB threads.
class BroadPhase {
 public:
  /// Throws InvalidInput if Embree cannot create its device.
  BroadPhase();
  ~BroadPhase();
  BroadPhase(const BroadPhase&) = delete;
  BroadPhase& operator=(const BroadPhase&) = delete;

  /// Pairs between A and B whose boxes overlap: vertex_face (vertex of A, face of B),
  /// face_vertex (face of A, vertex of B) and edge_edge (edge of A, edge of B). `out` is
  /// cleared first. Throws InvalidInput for a missing x0, an x1 of another size, a non-finite
  /// coordinate, an index out of range, or an inflation that is negative or not finite.
  void candidates(const ContactMesh& A, const ContactMesh& B, double inflation,
                  CandidatePairs& out);

  /// Self mode: A against itself. Excluded: a vertex with a face that contains it, an edge with
  /// itself, and two edges that share a vertex. face_vertex stays empty. Same throws.
  void self_candidates(const ContactMesh& A, double inflation, CandidatePairs& out);

  /// Below this many primitive pairs tested by brute force (#V_A #F_B + #F_A #V_B + #E_A #E_B;
  /// in self mode #V #F + #E² / 2), a call uses the brute force instead of Embree: for small
  /// meshes it is faster. 0 always uses Embree. The default, 5e5, lies between the crossovers
  /// measured by tools/broad_phase_bench.cpp (refitted calls, 2 shared cores): two icospheres of
  /// level 2 (3.3e5 tests) 0.21 ms brute force against 0.20 ms Embree, level 3 (5.3e6) 4.1 ms
  /// against 0.38 ms; self mode level 2 (1.7e5) 0.35 ms against 1.0 ms, level 3 (2.7e6) 3.2 ms
  /// against 1.3 ms.
  void set_brute_force_below(double pair_tests) { brute_force_below_ = pair_tests; }
  double brute_force_below() const { return brute_force_below_; }

  const BroadPhaseStats& stats() const { return stats_; }

  /// The default of set_brute_force_below().
  static constexpr double kDefaultBruteForceBelow = 5e5;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double brute_force_below_ = kDefaultBruteForceBelow;
  BroadPhaseStats stats_;
};

/// The reference: every pair tested on the exact double boxes, O(#A #B). Same outputs, order and
/// throws as BroadPhase::candidates().
void brute_force_candidates(const ContactMesh& A, const ContactMesh& B, double inflation,
                            CandidatePairs& out);
/// The reference of BroadPhase::self_candidates(), O(#A²).
void brute_force_self_candidates(const ContactMesh& A, double inflation, CandidatePairs& out);

}  // namespace balloon::detail
