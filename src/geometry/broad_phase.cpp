#include "geometry/broad_phase.hpp"

#include <embree3/rtcore.h>
#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <string>

#include "balloon/errors.hpp"
#include "common/fp_guard.hpp"

namespace balloon::detail {
namespace {

/// An axis-aligned box in double: lo[k] <= hi[k].
struct Box {
  double lo[3];
  double hi[3];
};

/// The exact test every output pair passes (closed boxes: touching counts).
inline bool overlap(const Box& a, const Box& b) {
  return a.lo[0] <= b.hi[0] && b.lo[0] <= a.hi[0] && a.lo[1] <= b.hi[1] && b.lo[1] <= a.hi[1] &&
         a.lo[2] <= b.hi[2] && b.lo[2] <= a.hi[2];
}

inline void merge(Box& a, const Box& b) {
  for (int k = 0; k < 3; ++k) {
    a.lo[k] = std::min(a.lo[k], b.lo[k]);
    a.hi[k] = std::max(a.hi[k], b.hi[k]);
  }
}

inline Box grown(Box b, double r) {
  for (int k = 0; k < 3; ++k) {
    b.lo[k] -= r;
    b.hi[k] += r;
  }
  return b;
}

/// The inflated boxes of one side's vertices, edges and faces.
struct SideBoxes {
  std::vector<Box> v, e, f;
};

int rows(const Faces* F) {
  return F ? static_cast<int>(F->rows()) : 0;
}
int rows(const Edges* E) {
  return E ? static_cast<int>(E->rows()) : 0;
}

void check_side(const ContactMesh& m, const char* side) {
  const std::string who = std::string("broad phase: side ") + side;
  if (!m.x0) throw InvalidInput(who + " has no start positions x0");
  const Vertices& x0 = *m.x0;
  if (m.x1 && m.x1->rows() != x0.rows())
    throw InvalidInput(who + ": x1 has " + std::to_string(m.x1->rows()) + " rows, x0 has " +
                       std::to_string(x0.rows()) + "; pass positions of the same vertices");
  for (const Vertices* X : {m.x0, m.x1}) {
    if (!X) continue;
    for (Eigen::Index i = 0; i < X->rows(); ++i)
      for (int k = 0; k < 3; ++k)
        if (!std::isfinite((*X)(i, k)))
          throw InvalidInput(who + ": vertex " + std::to_string(i) +
                             " has a non-finite coordinate in " + (X == m.x0 ? "x0" : "x1"));
  }
  const Eigen::Index nv = x0.rows();
  for (int f = 0; f < rows(m.F); ++f)
    for (int k = 0; k < 3; ++k)
      if ((*m.F)(f, k) < 0 || (*m.F)(f, k) >= nv)
        throw InvalidInput(who + ": face " + std::to_string(f) + " has vertex index " +
                           std::to_string((*m.F)(f, k)) + " outside [0, " + std::to_string(nv) +
                           ")");
  for (int e = 0; e < rows(m.E); ++e)
    for (int k = 0; k < 2; ++k)
      if ((*m.E)(e, k) < 0 || (*m.E)(e, k) >= nv)
        throw InvalidInput(who + ": edge " + std::to_string(e) + " has vertex index " +
                           std::to_string((*m.E)(e, k)) + " outside [0, " + std::to_string(nv) +
                           ")");
}

void check_inflation(double inflation) {
  if (!std::isfinite(inflation) || inflation < 0)
    throw InvalidInput("broad phase: the inflation must be a finite distance >= 0 (m)");
}

/// Boxes of every primitive: the box of its points at x0 and x1, grown by r on every side.
void side_boxes(const ContactMesh& m, double r, SideBoxes& out) {
  const Vertices& x0 = *m.x0;
  const Vertices& x1 = m.x1 ? *m.x1 : x0;
  const size_t nv = static_cast<size_t>(x0.rows());
  std::vector<Box> point(nv);
  for (size_t i = 0; i < nv; ++i) {
    const Eigen::Index ii = static_cast<Eigen::Index>(i);
    for (int k = 0; k < 3; ++k) {
      point[i].lo[k] = std::min(x0(ii, k), x1(ii, k));
      point[i].hi[k] = std::max(x0(ii, k), x1(ii, k));
    }
  }
  out.v.resize(nv);
  for (size_t i = 0; i < nv; ++i) out.v[i] = grown(point[i], r);
  out.e.resize(static_cast<size_t>(rows(m.E)));
  for (int e = 0; e < rows(m.E); ++e) {
    Box b = point[static_cast<size_t>((*m.E)(e, 0))];
    merge(b, point[static_cast<size_t>((*m.E)(e, 1))]);
    out.e[static_cast<size_t>(e)] = grown(b, r);
  }
  out.f.resize(static_cast<size_t>(rows(m.F)));
  for (int f = 0; f < rows(m.F); ++f) {
    Box b = point[static_cast<size_t>((*m.F)(f, 0))];
    merge(b, point[static_cast<size_t>((*m.F)(f, 1))]);
    merge(b, point[static_cast<size_t>((*m.F)(f, 2))]);
    out.f[static_cast<size_t>(f)] = grown(b, r);
  }
}

/// Which pairs of an overlapping (i, j) are kept.
enum class Keep {
  kAll,              // two sides: every overlapping pair
  kVertexNotInFace,  // self vertex-face: i (a vertex) is not a corner of face j
  kEdgesDisjoint,    // self edge-edge: i < j and the edges share no vertex
};

inline bool keep(Keep mode, const Faces* F, const Edges* E, int& i, int& j) {
  switch (mode) {
    case Keep::kAll:
      return true;
    case Keep::kVertexNotInFace:
      return (*F)(j, 0) != i && (*F)(j, 1) != i && (*F)(j, 2) != i;
    case Keep::kEdgesDisjoint: {
      if (i == j) return false;
      if (i > j) std::swap(i, j);
      const int a0 = (*E)(i, 0), a1 = (*E)(i, 1), b0 = (*E)(j, 0), b1 = (*E)(j, 1);
      return a0 != b0 && a0 != b1 && a1 != b0 && a1 != b1;
    }
  }
  return false;
}

/// Sorts lexicographically and drops duplicates: a counting sort on the first index (in
/// [0, n_first)), then each bucket sorted on its own (buckets are short: a primitive's neighbours).
void sort_unique(std::vector<std::pair<int, int>>& p, int n_first) {
  std::vector<int> start(static_cast<size_t>(n_first) + 1, 0);
  for (const auto& q : p) ++start[static_cast<size_t>(q.first) + 1];
  for (size_t i = 0; i < static_cast<size_t>(n_first); ++i) start[i + 1] += start[i];
  std::vector<int> second(p.size());
  {
    std::vector<int> at(start.begin(), start.end() - 1);
    for (const auto& q : p)
      second[static_cast<size_t>(at[static_cast<size_t>(q.first)]++)] = q.second;
  }
  size_t n = 0;
  for (size_t i = 0; i < static_cast<size_t>(n_first); ++i) {
    const auto first = second.begin() + start[i], last = second.begin() + start[i + 1];
    std::sort(first, last);
    for (auto it = first; it != last; ++it)
      if (it == first || *it != *(it - 1)) p[n++] = {static_cast<int>(i), *it};
  }
  p.resize(n);
}

/// Brute force over every (i, j) (j > i only for self edge-edge).
void brute_pairs(const std::vector<Box>& a, const std::vector<Box>& b, Keep mode, const Faces* F,
                 const Edges* E, std::vector<std::pair<int, int>>& out) {
  out.clear();
  const int na = static_cast<int>(a.size()), nb = static_cast<int>(b.size());
  for (int i = 0; i < na; ++i) {
    const Box& bi = a[static_cast<size_t>(i)];
    for (int j = mode == Keep::kEdgesDisjoint ? i + 1 : 0; j < nb; ++j) {
      if (!overlap(bi, b[static_cast<size_t>(j)])) continue;
      int ii = i, jj = j;
      if (keep(mode, F, E, ii, jj)) out.emplace_back(ii, jj);
    }
  }
}

double pair_tests(const ContactMesh& A, const ContactMesh& B) {
  const double va = static_cast<double>(A.x0->rows()), vb = static_cast<double>(B.x0->rows());
  return va * rows(B.F) + rows(A.F) * vb + static_cast<double>(rows(A.E)) * rows(B.E);
}

double self_pair_tests(const ContactMesh& A) {
  const double ne = rows(A.E);
  return static_cast<double>(A.x0->rows()) * rows(A.F) + 0.5 * ne * ne;
}

// --- float boxes for Embree ---------------------------------------------------------------------

// Embree drops a primitive whose box reaches beyond about ±1.8e18 (FLT_LARGE); coordinates relative
// to the centre are clamped to ±1e18 first. The clamp is monotone, so it keeps every overlap.
constexpr double kClamp = 1e18;

/// A float below d, and below lo - centre (the real number d rounds): d moved outward by 2^-21 of
/// its magnitude plus 1e-30, then rounded to the nearest float, which moves it back by at most
/// 2^-24 of its magnitude. Branch-free (the box upload is the broad phase's hottest loop).
inline float round_down(double d) {
  d = std::clamp(d, -kClamp, kClamp);
  return static_cast<float>(d - (std::abs(d) * 0x1p-21 + 1e-30));
}
/// A float above d and above hi - centre, likewise.
inline float round_up(double d) {
  d = std::clamp(d, -kClamp, kClamp);
  return static_cast<float>(d + (std::abs(d) * 0x1p-21 + 1e-30));
}

void on_error(void* user, RTCError, const char* message) {
  *static_cast<std::string*>(user) = message ? message : "unknown Embree error";
}

/// One Embree scene holding one user geometry (geomID 0) of `count` boxes.
struct Slot {
  RTCScene scene = nullptr;
  RTCGeometry geometry = nullptr;
  std::vector<float> boxes;  // 6 per primitive: lower x y z, upper x y z (relative to the centre)
  std::vector<float> next;   // the boxes of this call, compared with the uploaded ones
  unsigned count = 0;

  void release() {
    if (geometry) rtcReleaseGeometry(geometry);
    if (scene) rtcReleaseScene(scene);
    geometry = nullptr;
    scene = nullptr;
    count = 0;
    boxes.clear();
  }
};

void bounds_of(const RTCBoundsFunctionArguments* args) {
  const float* b =
      static_cast<const Slot*>(args->geometryUserPtr)->boxes.data() + 6 * size_t{args->primID};
  RTCBounds* o = args->bounds_o;
  o->lower_x = b[0];
  o->lower_y = b[1];
  o->lower_z = b[2];
  o->upper_x = b[3];
  o->upper_y = b[4];
  o->upper_z = b[5];
}

/// What rtcCollide's callback needs; it may run on several threads at once.
struct Collect {
  const std::vector<Box>* a = nullptr;
  const std::vector<Box>* b = nullptr;
  Keep mode = Keep::kAll;
  const Faces* F = nullptr;
  const Edges* E = nullptr;
  /// Per-thread buffers (kept by the BroadPhase between calls, so their capacity is reused).
  tbb::enumerable_thread_specific<std::vector<std::pair<int, int>>>* found = nullptr;
  std::atomic<bool> failed{false};
  std::atomic<long> reported{0};
};

void on_collide(void* user, RTCCollision* c, unsigned n) {
  Collect& s = *static_cast<Collect*>(user);
  try {
    s.reported.fetch_add(n, std::memory_order_relaxed);
    auto& out = s.found->local();
    for (unsigned k = 0; k < n; ++k) {
      int i = static_cast<int>(c[k].primID0), j = static_cast<int>(c[k].primID1);
      if (!overlap((*s.a)[static_cast<size_t>(i)], (*s.b)[static_cast<size_t>(j)])) continue;
      if (keep(s.mode, s.F, s.E, i, j)) out.emplace_back(i, j);
    }
  } catch (...) {  // (bad_alloc) never through Embree's C frames
    s.failed = true;
  }
}

}  // namespace

// --- brute force --------------------------------------------------------------------------------

void brute_force_candidates(const ContactMesh& A, const ContactMesh& B, double inflation,
                            CandidatePairs& out) {
  check_inflation(inflation);
  check_side(A, "A");
  check_side(B, "B");
  out.clear();
  SideBoxes a, b;
  side_boxes(A, inflation, a);
  side_boxes(B, inflation, b);
  brute_pairs(a.v, b.f, Keep::kAll, nullptr, nullptr, out.vertex_face);
  brute_pairs(a.f, b.v, Keep::kAll, nullptr, nullptr, out.face_vertex);
  brute_pairs(a.e, b.e, Keep::kAll, nullptr, nullptr, out.edge_edge);
}

void brute_force_self_candidates(const ContactMesh& A, double inflation, CandidatePairs& out) {
  check_inflation(inflation);
  check_side(A, "A");
  out.clear();
  SideBoxes a;
  side_boxes(A, inflation, a);
  brute_pairs(a.v, a.f, Keep::kVertexNotInFace, A.F, A.E, out.vertex_face);
  brute_pairs(a.e, a.e, Keep::kEdgesDisjoint, A.F, A.E, out.edge_edge);
}

// --- Embree -------------------------------------------------------------------------------------

struct BroadPhase::Impl {
  RTCDevice device = nullptr;
  std::string error;  // set by Embree's error callback
  Slot slots[6];      // side A: vertices, edges, faces; side B: vertices, edges, faces
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  bool has_centre = false;
  SideBoxes a, b;
  tbb::enumerable_thread_specific<std::vector<std::pair<int, int>>> found;

  Impl() {
    FpTrapGuard guard;
    device = rtcNewDevice("verbose=0");
    if (!device)
      throw InvalidInput("Embree: cannot create a device (error " +
                         std::to_string(rtcGetDeviceError(nullptr)) + ")");
    rtcSetDeviceErrorFunction(device, on_error, &error);
  }
  ~Impl() {
    FpTrapGuard guard;
    for (Slot& s : slots) s.release();
    if (device) rtcReleaseDevice(device);
  }

  void throw_if_error() {
    if (error.empty()) return;
    const std::string e = error;
    error.clear();
    throw InvalidInput("Embree: " + e);
  }

  /// Keeps the centre unless the boxes' midpoint moved away from it by more than their diagonal
  /// (so a static collider's float boxes stay bit-identical from call to call and are reused).
  void update_centre(const std::vector<Box>& v0, const std::vector<Box>* v1) {
    Box u{{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
           std::numeric_limits<double>::max()},
          {-std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(),
           -std::numeric_limits<double>::max()}};
    for (const Box& b0 : v0) merge(u, b0);
    if (v1)
      for (const Box& b1 : *v1) merge(u, b1);
    if (u.lo[0] > u.hi[0]) return;  // no vertex at all
    const Eigen::Vector3d lo(u.lo[0], u.lo[1], u.lo[2]), hi(u.hi[0], u.hi[1], u.hi[2]);
    const Eigen::Vector3d mid = 0.5 * lo + 0.5 * hi;
    if (!has_centre || (mid - centre).norm() > (hi - lo).norm()) {
      centre = mid;
      has_centre = true;
    }
  }

  /// Uploads `boxes` into `slot`: a new scene when the count changed, a refit when a box changed,
  /// nothing otherwise.
  void upload(Slot& slot, const std::vector<Box>& boxes, BroadPhaseStats& stats) {
    const size_t n = boxes.size();
    slot.next.resize(6 * n);
    for (size_t p = 0; p < n; ++p) {
      float* o = slot.next.data() + 6 * p;
      for (int k = 0; k < 3; ++k) {
        o[k] = round_down(boxes[p].lo[k] - centre(k));
        o[3 + k] = round_up(boxes[p].hi[k] - centre(k));
      }
    }
    FpTrapGuard guard;
    if (slot.scene && slot.count == n) {
      if (slot.next == slot.boxes) {
        ++stats.reused;
        return;
      }
      slot.boxes.swap(slot.next);
      rtcCommitGeometry(slot.geometry);
      rtcCommitScene(slot.scene);
      ++stats.refits;
      throw_if_error();
      return;
    }
    slot.release();
    if (n == 0) return;
    slot.boxes.swap(slot.next);
    slot.count = static_cast<unsigned>(n);
    slot.scene = rtcNewScene(device);
    // Two-level (dynamic) build of low quality: its per-geometry BVH is refitted, not rebuilt,
    // when the geometry's build quality is REFIT. rtcCollide itself needs only that the scenes
    // hold nothing but user geometries of one time step, committed, on one device.
    rtcSetSceneFlags(slot.scene, RTC_SCENE_FLAG_DYNAMIC);
    rtcSetSceneBuildQuality(slot.scene, RTC_BUILD_QUALITY_LOW);
    slot.geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(slot.geometry, slot.count);
    rtcSetGeometryUserData(slot.geometry, &slot);
    rtcSetGeometryBoundsFunction(slot.geometry, bounds_of, nullptr);
    rtcSetGeometryBuildQuality(slot.geometry, RTC_BUILD_QUALITY_REFIT);
    rtcCommitGeometry(slot.geometry);
    rtcAttachGeometryByID(slot.scene, slot.geometry, 0);
    rtcCommitScene(slot.scene);
    ++stats.builds;
    throw_if_error();
  }

  /// The overlapping pairs between the primitives of two slots (or one slot with itself).
  void collide(const Slot& s0, const Slot& s1, Collect& c, std::vector<std::pair<int, int>>& out,
               BroadPhaseStats& stats) {
    out.clear();
    if (s0.count == 0 || s1.count == 0) return;
    for (auto& v : found) v.clear();
    c.found = &found;
    {
      FpTrapGuard guard;
      rtcCollide(s0.scene, s1.scene, on_collide, &c);
      ++stats.collides;
    }
    throw_if_error();
    if (c.failed) throw std::bad_alloc();
    stats.reported += c.reported;
    size_t total = 0;
    for (const auto& v : found) total += v.size();
    out.reserve(total);
    for (const auto& v : found) out.insert(out.end(), v.begin(), v.end());
    sort_unique(out, static_cast<int>(s0.count));
  }
};

BroadPhase::BroadPhase() : impl_(std::make_unique<Impl>()) {}
BroadPhase::~BroadPhase() = default;

void BroadPhase::candidates(const ContactMesh& A, const ContactMesh& B, double inflation,
                            CandidatePairs& out) {
  check_inflation(inflation);
  check_side(A, "A");
  check_side(B, "B");
  if (pair_tests(A, B) < brute_force_below_) {
    ++stats_.brute;
    brute_force_candidates(A, B, inflation, out);
    return;
  }
  out.clear();
  Impl& m = *impl_;
  side_boxes(A, inflation, m.a);
  side_boxes(B, inflation, m.b);
  m.update_centre(m.a.v, &m.b.v);
  m.upload(m.slots[0], m.a.v, stats_);
  m.upload(m.slots[1], m.a.e, stats_);
  m.upload(m.slots[2], m.a.f, stats_);
  m.upload(m.slots[3], m.b.v, stats_);
  m.upload(m.slots[4], m.b.e, stats_);
  m.upload(m.slots[5], m.b.f, stats_);
  {
    Collect c;
    c.a = &m.a.v;
    c.b = &m.b.f;
    m.collide(m.slots[0], m.slots[5], c, out.vertex_face, stats_);
  }
  {
    Collect c;
    c.a = &m.a.f;
    c.b = &m.b.v;
    m.collide(m.slots[2], m.slots[3], c, out.face_vertex, stats_);
  }
  {
    Collect c;
    c.a = &m.a.e;
    c.b = &m.b.e;
    m.collide(m.slots[1], m.slots[4], c, out.edge_edge, stats_);
  }
}

void BroadPhase::self_candidates(const ContactMesh& A, double inflation, CandidatePairs& out) {
  check_inflation(inflation);
  check_side(A, "A");
  if (self_pair_tests(A) < brute_force_below_) {
    ++stats_.brute;
    brute_force_self_candidates(A, inflation, out);
    return;
  }
  out.clear();
  Impl& m = *impl_;
  side_boxes(A, inflation, m.a);
  m.update_centre(m.a.v, nullptr);
  m.upload(m.slots[0], m.a.v, stats_);
  m.upload(m.slots[1], m.a.e, stats_);
  m.upload(m.slots[2], m.a.f, stats_);
  {
    Collect c;
    c.a = &m.a.v;
    c.b = &m.a.f;
    c.mode = Keep::kVertexNotInFace;
    c.F = A.F;
    m.collide(m.slots[0], m.slots[2], c, out.vertex_face, stats_);
  }
  {
    Collect c;
    c.a = &m.a.e;
    c.b = &m.a.e;
    c.mode = Keep::kEdgesDisjoint;
    c.E = A.E;
    m.collide(m.slots[1], m.slots[1], c, out.edge_edge, stats_);
  }
}

}  // namespace balloon::detail
