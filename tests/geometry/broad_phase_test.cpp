#include "geometry/broad_phase.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "balloon/errors.hpp"
#include "balloon/geometry/icosphere.hpp"

using namespace balloon;
using detail::BroadPhase;
using detail::CandidatePairs;
using detail::ContactMesh;
using Pairs = std::vector<std::pair<int, int>>;

namespace {

// --- the independent truth: boxes from the positions, every pair tested
// ---------------------------

struct Aabb {
  Eigen::Vector3d lo, hi;
};

/// Box of the given vertices at x0 and x1, grown by r (the order of operations of the contract:
/// min and max over the points, then +-r).
Aabb box_of(const Vertices& x0, const Vertices& x1, std::initializer_list<int> vertices, double r) {
  Aabb b{Eigen::Vector3d::Constant(INFINITY), Eigen::Vector3d::Constant(-INFINITY)};
  for (int v : vertices)
    for (const Vertices* X : {&x0, &x1})
      for (int k = 0; k < 3; ++k) {
        b.lo(k) = std::min(b.lo(k), (*X)(v, k));
        b.hi(k) = std::max(b.hi(k), (*X)(v, k));
      }
  b.lo.array() -= r;
  b.hi.array() += r;
  return b;
}

bool touch(const Aabb& a, const Aabb& b) {
  return (a.lo.array() <= b.hi.array()).all() && (b.lo.array() <= a.hi.array()).all();
}

struct Prims {
  std::vector<Aabb> v, e, f;
};

Prims prims(const ContactMesh& m, double r) {
  const Vertices& x1 = m.x1 ? *m.x1 : *m.x0;
  Prims p;
  for (int i = 0; i < m.x0->rows(); ++i) p.v.push_back(box_of(*m.x0, x1, {i}, r));
  if (m.E)
    for (int e = 0; e < m.E->rows(); ++e)
      p.e.push_back(box_of(*m.x0, x1, {(*m.E)(e, 0), (*m.E)(e, 1)}, r));
  if (m.F)
    for (int f = 0; f < m.F->rows(); ++f)
      p.f.push_back(box_of(*m.x0, x1, {(*m.F)(f, 0), (*m.F)(f, 1), (*m.F)(f, 2)}, r));
  return p;
}

Pairs all_pairs(const std::vector<Aabb>& a, const std::vector<Aabb>& b) {
  Pairs out;
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = 0; j < b.size(); ++j)
      if (touch(a[i], b[j])) out.emplace_back(static_cast<int>(i), static_cast<int>(j));
  return out;
}

CandidatePairs truth(const ContactMesh& A, const ContactMesh& B, double r) {
  const Prims a = prims(A, r), b = prims(B, r);
  CandidatePairs t;
  t.vertex_face = all_pairs(a.v, b.f);
  t.face_vertex = all_pairs(a.f, b.v);
  t.edge_edge = all_pairs(a.e, b.e);
  return t;
}

CandidatePairs self_truth(const ContactMesh& A, double r) {
  const Prims a = prims(A, r);
  CandidatePairs t;
  for (auto [v, f] : all_pairs(a.v, a.f))
    if ((*A.F)(f, 0) != v && (*A.F)(f, 1) != v && (*A.F)(f, 2) != v)
      t.vertex_face.emplace_back(v, f);
  for (auto [e0, e1] : all_pairs(a.e, a.e)) {
    const std::set<int> s{(*A.E)(e0, 0), (*A.E)(e0, 1), (*A.E)(e1, 0), (*A.E)(e1, 1)};
    if (e0 < e1 && s.size() == 4) t.edge_edge.emplace_back(e0, e1);
  }
  return t;
}

void require_equal(const CandidatePairs& got, const CandidatePairs& want) {
  REQUIRE(got.vertex_face == want.vertex_face);
  REQUIRE(got.face_vertex == want.face_vertex);
  REQUIRE(got.edge_edge == want.edge_edge);
}

/// Embree (threshold 0), the brute force and the truth agree; returns the pairs.
CandidatePairs check_pair(BroadPhase& bp, const ContactMesh& A, const ContactMesh& B, double r) {
  CandidatePairs embree, brute;
  bp.candidates(A, B, r, embree);
  detail::brute_force_candidates(A, B, r, brute);
  const CandidatePairs t = truth(A, B, r);
  require_equal(brute, t);
  require_equal(embree, t);
  return embree;
}

CandidatePairs check_self(BroadPhase& bp, const ContactMesh& A, double r) {
  CandidatePairs embree, brute;
  bp.self_candidates(A, r, embree);
  detail::brute_force_self_candidates(A, r, brute);
  const CandidatePairs t = self_truth(A, r);
  require_equal(brute, t);
  require_equal(embree, t);
  return embree;
}

Vertices translated(const Vertices& V, const Eigen::Vector3d& t) {
  Vertices X = V;
  X.rowwise() += t.transpose();
  return X;
}

Vertices jittered(const Vertices& V, double amplitude, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  Vertices X = V;
  for (Eigen::Index i = 0; i < X.rows(); ++i)
    for (int k = 0; k < 3; ++k) X(i, k) += u(rng);
  return X;
}

}  // namespace

TEST_CASE("broad phase two icospheres at several gaps equal the brute force", "[broad_phase]") {
  const TriMesh s = icosphere(3, 1.0);
  const double r = 0.01;
  BroadPhase bp;
  bp.set_brute_force_below(0);  // Embree always
  for (double gap : {-0.3, -0.01, 0.0, 0.015, 0.02, 0.0201, 0.05, 1.0}) {
    INFO("gap " << gap);
    const Vertices xb = translated(s.V(), {2.0 + gap, 0.0, 0.0});
    const ContactMesh A{&s.V(), nullptr, &s.F(), &s.edges()};
    const ContactMesh B{&xb, nullptr, &s.F(), &s.edges()};
    const CandidatePairs p = check_pair(bp, A, B, r);
    // The spheres' nearest points are `gap` apart; boxes grown by r on both sides meet below 2 r.
    if (gap <= 0.015) CHECK(p.vertex_face.size() > 0);
    if (gap <= 0.015) CHECK(p.edge_edge.size() > 0);
    if (gap >= 0.05) CHECK(p.size() == 0);
  }
  CHECK(bp.stats().collides > 0);
  CHECK(bp.stats().brute == 0);
}

TEST_CASE("broad phase swept icospheres equal the brute force", "[broad_phase]") {
  const TriMesh s = icosphere(3, 1.0);
  const double r = 0.005;
  BroadPhase bp;
  bp.set_brute_force_below(0);
  for (double gap : {-0.05, 0.02, 0.1, 0.3}) {
    INFO("gap " << gap);
    // A moves towards B by 0.1 with a jitter, B is swept sideways with a jitter.
    const Vertices a1 = jittered(translated(s.V(), {0.1, 0.0, 0.0}), 0.01, 1);
    const Vertices b0 = translated(s.V(), {2.0 + gap, 0.0, 0.0});
    const Vertices b1 = jittered(translated(b0, {0.0, 0.2, 0.0}), 0.01, 2);
    const ContactMesh A{&s.V(), &a1, &s.F(), &s.edges()};
    const ContactMesh B{&b0, &b1, &s.F(), &s.edges()};
    const CandidatePairs p = check_pair(bp, A, B, r);
    if (gap <= 0.1) CHECK(p.size() > 0);
    // Static B: a subset of the swept pairs' count is not required, only the equality.
    const ContactMesh B_static{&b0, nullptr, &s.F(), &s.edges()};
    check_pair(bp, A, B_static, r);
  }
}

TEST_CASE("broad phase point cloud against an icosphere equals the brute force", "[broad_phase]") {
  const TriMesh s = icosphere(3, 1.0);
  const Vertices cloud = jittered(translated(icosphere(2, 0.5).V(), {1.3, 0.2, 0.0}), 0.05, 3);
  const Faces no_faces(0, 3);
  BroadPhase bp;
  bp.set_brute_force_below(0);
  for (const Faces* F : {static_cast<const Faces*>(nullptr), &no_faces}) {
    const ContactMesh A{&cloud, nullptr, F, nullptr};
    const ContactMesh B{&s.V(), nullptr, &s.F(), &s.edges()};
    const CandidatePairs p = check_pair(bp, A, B, 0.02);
    CHECK(p.vertex_face.size() > 0);
    CHECK(p.face_vertex.empty());
    CHECK(p.edge_edge.empty());
    const CandidatePairs q = check_pair(bp, B, A, 0.02);  // the cloud on side B
    CHECK(q.face_vertex.size() == p.vertex_face.size());
  }
}

TEST_CASE("broad phase self mode on a squashed icosphere equals the brute force", "[broad_phase]") {
  const TriMesh s = icosphere(3, 1.0);
  Vertices X = s.V();
  X.col(2) *= 0.002;  // top and bottom 0.004 apart at the poles: within 2 r
  const double r = 0.003;
  const ContactMesh A{&X, nullptr, &s.F(), &s.edges()};
  BroadPhase bp;
  bp.set_brute_force_below(0);
  const CandidatePairs p = check_self(bp, A, r);
  CHECK(p.face_vertex.empty());
  // Top (z > 0) against bottom (z < 0) pairs exist.
  long across = 0;
  for (auto [v, f] : p.vertex_face) {
    double zf = 0;
    for (int k = 0; k < 3; ++k) zf += s.V()(s.F()(f, k), 2);
    if (s.V()(v, 2) * zf < 0) ++across;
  }
  CHECK(across > 100);
  for (auto [v, f] : p.vertex_face) REQUIRE((s.F().row(f).array() != v).all());
  for (auto [e0, e1] : p.edge_edge) {
    REQUIRE(e0 < e1);
    const auto a = s.edges().row(e0), b = s.edges().row(e1);
    REQUIRE((a(0) != b(0) && a(0) != b(1) && a(1) != b(0) && a(1) != b(1)));
  }
  // Swept self mode too.
  const Vertices X1 = jittered(X, 0.002, 4);
  const ContactMesh A_swept{&X, &X1, &s.F(), &s.edges()};
  check_self(bp, A_swept, r);
}

TEST_CASE("broad phase repeated calls after moving vertices refit and equal the brute force",
          "[broad_phase]") {
  const TriMesh s = icosphere(3, 1.0);
  const Vertices collider = translated(icosphere(3, 1.0).V(), {2.02, 0.0, 0.0});
  const ContactMesh B{&collider, nullptr, &s.F(), &s.edges()};
  BroadPhase bp;
  bp.set_brute_force_below(0);
  Vertices X = s.V();
  for (int call = 0; call < 6; ++call) {
    INFO("call " << call);
    X = jittered(X, 0.004, 10 + static_cast<unsigned>(call));
    X.col(0).array() += 0.01;  // drifts into the collider
    const ContactMesh A{&X, nullptr, &s.F(), &s.edges()};
    check_pair(bp, A, B, 0.005);
    Vertices Xs = X;
    Xs.col(2) *= 0.01;  // and squashed, for self contact on the same scenes
    const ContactMesh As{&Xs, nullptr, &s.F(), &s.edges()};
    check_self(bp, As, 0.005);
  }
  const auto& st = bp.stats();
  CHECK(st.builds == 6);  // each of the six scenes built once
  CHECK(st.refits > 0);
  CHECK(st.reused > 0);  // the static collider's scenes
}

TEST_CASE("broad phase 10 km up keeps exactness", "[broad_phase]") {
  const TriMesh s = icosphere(3, 1.0);
  const Eigen::Vector3d up(0.0, 0.0, 1e4);
  BroadPhase bp;
  bp.set_brute_force_below(0);
  for (double gap : {-0.01, 0.0, 0.01, 0.02, 0.03}) {
    INFO("gap " << gap);
    const Vertices xa = translated(s.V(), up);
    const Vertices xa1 = jittered(xa, 1e-3, 5);
    const Vertices xb = translated(s.V(), up + Eigen::Vector3d(0.0, 0.0, 2.0 + gap));
    const ContactMesh A{&xa, &xa1, &s.F(), &s.edges()};
    const ContactMesh B{&xb, nullptr, &s.F(), &s.edges()};
    check_pair(bp, A, B, 0.01);
    check_self(bp, A, 0.01);
  }
}

TEST_CASE("broad phase boxes that touch exactly count and one ulp apart do not", "[broad_phase]") {
  // A point at z = 10 km and a triangle whose lowest corner is 2 r above it: the boxes grown by r
  // touch exactly in double (r = 2^-7 and every sum exact).
  const double r = 0.0078125, z = 1e4;
  Vertices p(1, 3);
  p << 0.0, 0.0, z;
  const Faces F = (Faces(1, 3) << 0, 1, 2).finished();
  const Edges E = (Edges(3, 2) << 0, 1, 0, 2, 1, 2).finished();
  const Edges pE(0, 2);
  BroadPhase bp;
  bp.set_brute_force_below(0);
  for (int ulps = 0; ulps <= 2; ++ulps) {
    INFO("ulps " << ulps);
    double zb = z + 2 * r;
    for (int k = 0; k < ulps; ++k) zb = std::nextafter(zb, INFINITY);
    Vertices t(3, 3);
    t << -1.0, -1.0, zb, 1.0, -1.0, zb, 0.0, 1.0, zb + 1.0;
    const ContactMesh A{&p, nullptr, nullptr, &pE};
    const ContactMesh B{&t, nullptr, &F, &E};
    const CandidatePairs c = check_pair(bp, A, B, r);
    CHECK(c.vertex_face.size() == (ulps == 0 ? 1u : 0u));
  }
}

TEST_CASE("broad phase below the threshold uses the brute force", "[broad_phase]") {
  const TriMesh s = icosphere(1, 1.0);
  const Vertices xb = translated(s.V(), {2.0, 0.0, 0.0});
  const ContactMesh A{&s.V(), nullptr, &s.F(), &s.edges()};
  const ContactMesh B{&xb, nullptr, &s.F(), &s.edges()};
  BroadPhase bp;
  check_pair(bp, A, B, 0.05);
  check_self(bp, A, 0.05);
  CHECK(bp.stats().brute == 2);
  CHECK(bp.stats().collides == 0);
  // Level 3 (5.3e6 pair tests) is above the default threshold: Embree.
  const TriMesh big = icosphere(3, 1.0);
  const Vertices xbig = translated(big.V(), {2.0, 0.0, 0.0});
  check_pair(bp, ContactMesh{&big.V(), nullptr, &big.F(), &big.edges()},
             ContactMesh{&xbig, nullptr, &big.F(), &big.edges()}, 0.05);
  CHECK(bp.stats().brute == 2);
  CHECK(bp.stats().collides == 3);
}

TEST_CASE("broad phase rejects bad input", "[broad_phase]") {
  const TriMesh s = icosphere(1, 1.0);
  BroadPhase bp;
  CandidatePairs out;
  const ContactMesh A{&s.V(), nullptr, &s.F(), &s.edges()};
  CHECK_THROWS_AS(bp.candidates(A, A, -1.0, out), InvalidInput);
  CHECK_THROWS_AS(bp.candidates(A, A, NAN, out), InvalidInput);
  const ContactMesh none{nullptr, nullptr, nullptr, nullptr};
  CHECK_THROWS_AS(bp.candidates(A, none, 0.1, out), InvalidInput);
  const Vertices short_x1 = s.V().topRows(3);
  CHECK_THROWS_AS(bp.self_candidates(ContactMesh{&s.V(), &short_x1, &s.F(), nullptr}, 0.1, out),
                  InvalidInput);
  Vertices bad = s.V();
  bad(4, 1) = NAN;
  CHECK_THROWS_AS(bp.candidates(A, ContactMesh{&bad, nullptr, nullptr, nullptr}, 0.1, out),
                  InvalidInput);
  Faces F = s.F();
  F(3, 2) = static_cast<int>(s.V().rows());
  CHECK_THROWS_AS(
      detail::brute_force_self_candidates(ContactMesh{&s.V(), nullptr, &F, nullptr}, 0.1, out),
      InvalidInput);
}
