// The explicit step's two passes over the mesh, 4 edges or 4 faces at a time with AVX2 (double
// precision): spring_damping_survey_avx2 and volume_gradient_range_avx2, chosen at run time by
// spring_damping_survey and volume_gradient_range (forces.cpp) when the CPU has AVX2. The
// functions here carry __attribute__((target("avx2"))); the file needs no -mavx2, so nothing
// else in it (or inlined from headers elsewhere) is built for AVX2, and the default build still
// runs on any x86-64.
//
// Edges, per group of 4: 16 row loads (x_i, x_j, v_i, v_j; 4 doubles each, the 4th the next
// row's x and unused, or masked to 3 in a group with the last vertex, so no read past the
// array), x_j − x_i per edge, a 4×4 transpose to dx, dy, dz; the same for the velocities; the
// lengths, 1/L, tension, damping and force in 4 lanes; the forces transposed back to rows and
// added to both vertices edge by edge, in edge order (a vertex can appear twice in a group).
// Faces likewise: 12 row loads, three transposes, the cross products in lanes, 12 row adds.
//
// The operations are the scalar kernels' (spring_damping_edge, volume_gradient_range_scalar), in
// the same order and without fused multiply-adds (FMA is not enabled for these functions, and the
// file is built with -ffp-contract=off as well); IEEE square root and division are correctly
// rounded in either unit. So forces, lengths, volume and gradient are bit-identical to the scalar
// kernels' (tested), and a run is the same with or without AVX2. The sums are too: the energy
// and volume terms are computed in lanes and added in edge (face) order, and a group of edges is
// handed to the scalar survey only when one of its edges beats the running maximum of stretch or
// jump, which the lanes test against that maximum exactly as the scalar loop would; otherwise
// the scalar loop would change nothing in the group either.

#include "physics/forces.hpp"

#if BALLOON_AVX2_KERNELS

#include <immintrin.h>

namespace balloon::detail {

bool avx2_kernels_available() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2");
}

namespace {

#define BALLOON_AVX2 __attribute__((target("avx2")))

/// x, y, z of the rows r0..r3 (each [x, y, z, 0]) as three vectors of 4 lanes.
BALLOON_AVX2 inline void transpose3(__m256d r0, __m256d r1, __m256d r2, __m256d r3, __m256d& X, __m256d& Y,
                                     __m256d& Z) {
  const __m256d lo01 = _mm256_unpacklo_pd(r0, r1);  // r0x r1x r0z r1z
  const __m256d hi01 = _mm256_unpackhi_pd(r0, r1);  // r0y r1y r0w r1w
  const __m256d lo23 = _mm256_unpacklo_pd(r2, r3);
  const __m256d hi23 = _mm256_unpackhi_pd(r2, r3);
  X = _mm256_permute2f128_pd(lo01, lo23, 0x20);
  Y = _mm256_permute2f128_pd(hi01, hi23, 0x20);
  Z = _mm256_permute2f128_pd(lo01, lo23, 0x31);
}

/// A row as 4 doubles (x, y, z and the next row's x) or, where that would read past the array, 3.
struct WholeRow {
  BALLOON_AVX2 __m256d operator()(const double* q) const { return _mm256_loadu_pd(q); }
};
struct MaskedRow {
  __m256i mask;
  BALLOON_AVX2 __m256d operator()(const double* q) const { return _mm256_maskload_pd(q, mask); }
};

/// x_j − x_i and v_j − v_i of 4 edges as dx, dy, dz and wx, wy, wz (4 lanes each), rows read
/// by `load` (its 4th lane is never used).
template <class Load>
BALLOON_AVX2 inline void gather(const double* x, const double* v, int i0, int j0, int i1, int j1, int i2, int j2,
                                int i3, int j3, Load load, __m256d& dx, __m256d& dy, __m256d& dz, __m256d& wx,
                                __m256d& wy, __m256d& wz) {
  transpose3(_mm256_sub_pd(load(x + 3 * j0), load(x + 3 * i0)), _mm256_sub_pd(load(x + 3 * j1), load(x + 3 * i1)),
             _mm256_sub_pd(load(x + 3 * j2), load(x + 3 * i2)), _mm256_sub_pd(load(x + 3 * j3), load(x + 3 * i3)),
             dx, dy, dz);
  transpose3(_mm256_sub_pd(load(v + 3 * j0), load(v + 3 * i0)), _mm256_sub_pd(load(v + 3 * j1), load(v + 3 * i1)),
             _mm256_sub_pd(load(v + 3 * j2), load(v + 3 * i2)), _mm256_sub_pd(load(v + 3 * j3), load(v + 3 * i3)),
             wx, wy, wz);
}

/// The force rows of a range, with the last first vertex's row held in registers: edges sorted
/// by their first vertex (as TriMesh lists them) add to it several times running, which through
/// memory would be a chain of store-to-load forwards. The held row is written back before any
/// other edge's first vertex is loaded, and a second vertex is never the held one (but for a
/// degenerate edge i = j, handled in the registers), so every row gets the scalar kernel's adds
/// in its order.
struct HeldRow {
  double* f;
  int held = -1;
  __m128d xy = _mm_setzero_pd(), z = _mm_setzero_pd();

  BALLOON_AVX2 void flush() {
    if (held >= 0) {
      _mm_storeu_pd(f + 3 * held, xy);
      _mm_store_sd(f + 3 * held + 2, z);
    }
  }
  BALLOON_AVX2 void add(int i, int j, __m128d fxy, __m128d fz) {
    if (i != held) {
      flush();
      held = i;
      xy = _mm_loadu_pd(f + 3 * i);
      z = _mm_load_sd(f + 3 * i + 2);
    }
    xy = _mm_add_pd(xy, fxy);
    z = _mm_add_sd(z, fz);
    if (j == held) {
      xy = _mm_sub_pd(xy, fxy);
      z = _mm_sub_sd(z, fz);
    } else {
      double* pj = f + 3 * j;
      _mm_storeu_pd(pj, _mm_sub_pd(_mm_loadu_pd(pj), fxy));
      _mm_store_sd(pj + 2, _mm_sub_sd(_mm_load_sd(pj + 2), fz));
    }
  }
};

}  // namespace

BALLOON_AVX2 EdgeSurvey spring_damping_survey_avx2(const Edges& E, const Eigen::VectorXd& rest,
                                                   const Eigen::VectorXd& k, double c, const Vertices& X,
                                                   const Vertices& Vel, Eigen::Index begin, Eigen::Index end,
                                                   const double* before, double* lengths, Vertices& out) {
  const int* __restrict ed = E.data();
  const double* __restrict x = X.data();
  const double* __restrict v = Vel.data();
  const double* __restrict r = rest.data();
  const double* __restrict kk = k.data();
  double* __restrict f = out.data();
  SurveyAccumulator survey{r, kk, before};
  HeldRow held{f};
  // a row is loaded as 4 doubles, x y z of vertex i and x of i + 1 (unused), except in a group
  // with the last vertex, where a masked load keeps within the array
  const __m256i last = _mm256_set1_epi32(static_cast<int>(X.rows()) - 2);
  const __m256i row = _mm256_set_epi64x(0, -1, -1, -1);  // x, y, z of a row; never the next row's x
  const __m256d one = _mm256_set1_pd(1.0), half = _mm256_set1_pd(0.5), cc = _mm256_set1_pd(c);
  const __m256d sign = _mm256_set1_pd(-0.0);
  Eigen::Index e = begin;
  for (; e + 4 <= end; e += 4) {
    const int* p = ed + 2 * e;
    const int i0 = p[0], j0 = p[1], i1 = p[2], j1 = p[3], i2 = p[4], j2 = p[5], i3 = p[6], j3 = p[7];
    __m256d dx, dy, dz, wx, wy, wz;
    const bool has_last = _mm256_movemask_epi8(
        _mm256_cmpgt_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)), last));
    if (__builtin_expect(!has_last, 1)) {
      gather(x, v, i0, j0, i1, j1, i2, j2, i3, j3, WholeRow{}, dx,
             dy, dz, wx, wy, wz);
    } else {
      gather(x, v, i0, j0, i1, j1, i2, j2, i3, j3, MaskedRow{row},
             dx, dy, dz, wx, wy, wz);
    }
    // the scalar kernel's operations, in its order (spring_damping_edge)
    const __m256d L = _mm256_sqrt_pd(
        _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)), _mm256_mul_pd(dz, dz)));
    const __m256d inv = _mm256_div_pd(one, L);
    const __m256d ux = _mm256_mul_pd(dx, inv), uy = _mm256_mul_pd(dy, inv), uz = _mm256_mul_pd(dz, inv);
    const __m256d rate =
        _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(wx, ux), _mm256_mul_pd(wy, uy)), _mm256_mul_pd(wz, uz));
    const __m256d L0 = _mm256_loadu_pd(r + e), ke = _mm256_loadu_pd(kk + e);
    const __m256d stretch = _mm256_sub_pd(L, L0);
    const __m256d s = _mm256_add_pd(_mm256_mul_pd(ke, stretch), _mm256_mul_pd(cc, rate));
    const __m256d fx = _mm256_mul_pd(s, ux), fy = _mm256_mul_pd(s, uy), fz = _mm256_mul_pd(s, uz);
    // rows of the forces: t0 = fx0 fy0 fx2 fy2, t1 = fx1 fy1 fx3 fy3
    const __m256d t0 = _mm256_unpacklo_pd(fx, fy), t1 = _mm256_unpackhi_pd(fx, fy);
    const __m128d zlo = _mm256_castpd256_pd128(fz), zhi = _mm256_extractf128_pd(fz, 1);
    held.add(i0, j0, _mm256_castpd256_pd128(t0), zlo);
    held.add(i1, j1, _mm256_castpd256_pd128(t1), _mm_unpackhi_pd(zlo, zlo));
    held.add(i2, j2, _mm256_extractf128_pd(t0, 1), zhi);
    held.add(i3, j3, _mm256_extractf128_pd(t1, 1), _mm_unpackhi_pd(zhi, zhi));
    // the survey: ½ k (L − L0)² summed in edge order, as spring_energy_term and the scalar loop
    alignas(32) double term[4];
    _mm256_store_pd(term, _mm256_mul_pd(_mm256_mul_pd(_mm256_mul_pd(half, ke), stretch), stretch));
    survey.energy += term[0];
    survey.energy += term[1];
    survey.energy += term[2];
    survey.energy += term[3];
    // a new maximum in the group (L > best L0, or |L − before| > jump L0, against the maxima so
    // far, which no edge of the group can have raised unless one of them passes this test)
    __m256d beats = _mm256_cmp_pd(L, _mm256_mul_pd(_mm256_set1_pd(survey.best), L0), _CMP_GT_OQ);
    if (before) {
      const __m256d jump = _mm256_andnot_pd(sign, _mm256_sub_pd(L, _mm256_loadu_pd(before + e)));
      beats = _mm256_or_pd(beats, _mm256_cmp_pd(jump, _mm256_mul_pd(_mm256_set1_pd(survey.jump_best), L0), _CMP_GT_OQ));
    }
    if (_mm256_movemask_pd(beats)) {
      alignas(32) double len[4];
      _mm256_store_pd(len, L);
      for (int q = 0; q < 4; ++q) survey.add_extremes(e + q, len[q]);
    }
    _mm256_storeu_pd(lengths + e, L);
  }
  held.flush();
  for (; e < end; ++e) {
    const double L = spring_damping_edge(ed, x, v, r, kk, c, e, f);
    survey.add(e, L);
    lengths[e] = L;
  }
  return survey.result();
}

BALLOON_AVX2 double volume_gradient_range_avx2(const Faces& F, const Vertices& X, const Eigen::Vector3d& ref,
                                               Eigen::Index begin, Eigen::Index end, Vertices& GV) {
  const double* __restrict x = X.data();
  const int* __restrict fc = F.data();
  double* __restrict g = GV.data();
  // ref as a row [rx, ry, rz, 0], taken from each vertex row before the transpose: the scalar
  // kernel's x − r, element by element
  const __m256d r = _mm256_set_pd(0.0, ref.z(), ref.y(), ref.x());
  const __m256d sixth = _mm256_set1_pd(1.0 / 6.0);
  const __m256i row = _mm256_set_epi64x(0, -1, -1, -1);
  const __m256i last = _mm256_set1_epi32(static_cast<int>(X.rows()) - 2);
  double six = 0;
  Eigen::Index t = begin;
  for (; t + 4 <= end; t += 4) {
    const int* p = fc + 3 * t;  // a0 b0 c0 a1 b1 c1 a2 b2 c2 a3 b3 c3
    const __m256i lo = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p));
    const __m128i hi = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 8));
    const bool has_last = _mm256_movemask_epi8(_mm256_cmpgt_epi32(lo, last)) |
                          _mm_movemask_epi8(_mm_cmpgt_epi32(hi, _mm256_castsi256_si128(last)));
    __m256d ax, ay, az, bx, by, bz, cx, cy, cz;
    auto corners = [&](auto load) BALLOON_AVX2 {
      transpose3(_mm256_sub_pd(load(x + 3 * p[0]), r), _mm256_sub_pd(load(x + 3 * p[3]), r),
                 _mm256_sub_pd(load(x + 3 * p[6]), r), _mm256_sub_pd(load(x + 3 * p[9]), r), ax, ay, az);
      transpose3(_mm256_sub_pd(load(x + 3 * p[1]), r), _mm256_sub_pd(load(x + 3 * p[4]), r),
                 _mm256_sub_pd(load(x + 3 * p[7]), r), _mm256_sub_pd(load(x + 3 * p[10]), r), bx, by, bz);
      transpose3(_mm256_sub_pd(load(x + 3 * p[2]), r), _mm256_sub_pd(load(x + 3 * p[5]), r),
                 _mm256_sub_pd(load(x + 3 * p[8]), r), _mm256_sub_pd(load(x + 3 * p[11]), r), cx, cy, cz);
    };
    if (__builtin_expect(!has_last, 1))
      corners(WholeRow{});
    else
      corners(MaskedRow{row});
    // 6 V_tet = (a × b) · c, and (1/6)(b − a) × (c − a): the scalar kernel's operations in its order
    const __m256d term = _mm256_add_pd(
        _mm256_add_pd(_mm256_mul_pd(_mm256_sub_pd(_mm256_mul_pd(ay, bz), _mm256_mul_pd(az, by)), cx),
                      _mm256_mul_pd(_mm256_sub_pd(_mm256_mul_pd(az, bx), _mm256_mul_pd(ax, bz)), cy)),
        _mm256_mul_pd(_mm256_sub_pd(_mm256_mul_pd(ax, by), _mm256_mul_pd(ay, bx)), cz));
    const __m256d ux = _mm256_sub_pd(bx, ax), uy = _mm256_sub_pd(by, ay), uz = _mm256_sub_pd(bz, az);
    const __m256d vx = _mm256_sub_pd(cx, ax), vy = _mm256_sub_pd(cy, ay), vz = _mm256_sub_pd(cz, az);
    const __m256d nx = _mm256_mul_pd(_mm256_sub_pd(_mm256_mul_pd(uy, vz), _mm256_mul_pd(uz, vy)), sixth);
    const __m256d ny = _mm256_mul_pd(_mm256_sub_pd(_mm256_mul_pd(uz, vx), _mm256_mul_pd(ux, vz)), sixth);
    const __m256d nz = _mm256_mul_pd(_mm256_sub_pd(_mm256_mul_pd(ux, vy), _mm256_mul_pd(uy, vx)), sixth);
    alignas(32) double terms[4];
    _mm256_store_pd(terms, term);
    six += terms[0];
    six += terms[1];
    six += terms[2];
    six += terms[3];
    const __m256d t0 = _mm256_unpacklo_pd(nx, ny), t1 = _mm256_unpackhi_pd(nx, ny);
    const __m128d zlo = _mm256_castpd256_pd128(nz), zhi = _mm256_extractf128_pd(nz, 1);
    const __m128d xy[4] = {_mm256_castpd256_pd128(t0), _mm256_castpd256_pd128(t1), _mm256_extractf128_pd(t0, 1),
                           _mm256_extractf128_pd(t1, 1)};
    const __m128d z[4] = {zlo, _mm_unpackhi_pd(zlo, zlo), zhi, _mm_unpackhi_pd(zhi, zhi)};
    for (int q = 0; q < 4; ++q)
      for (int corner = 0; corner < 3; ++corner) {
        double* o = g + 3 * p[3 * q + corner];
        _mm_storeu_pd(o, _mm_add_pd(_mm_loadu_pd(o), xy[q]));
        _mm_store_sd(o + 2, _mm_add_sd(_mm_load_sd(o + 2), z[q]));
      }
  }
  if (t < end) six += volume_gradient_range_scalar(F, X, ref, t, end, GV);
  return six;
}

}  // namespace balloon::detail

#endif  // BALLOON_AVX2_KERNELS
