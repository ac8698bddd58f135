// What the contact broad phase costs: BroadPhase (Embree's rtcCollide) against the brute force, for
// two icospheres of radius 1 whose surfaces are 0.01 apart (inflation 0.005 per box, so the pairs
// within 0.01 are candidates; mode "pair"), and for self mode on the round icosphere (mode "round":
// few pairs, the usual case) and on one squashed flat (mode "flat", z x 0.002: top and bottom
// within 0.004, so every vertex meets the faces across).
//   build/balloon_broad_phase_bench [max_level=5] [repeats=5] [pair|round|flat]
// Columns: the first call (scenes built), the median of `repeats` calls after every vertex moved
// (scenes refitted), the median brute force, the number of candidate pairs, the pairs Embree
// reported per call before the exact test, and the scenes built and refitted.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <vector>

#include "balloon/geometry/icosphere.hpp"
#include "geometry/broad_phase.hpp"

using namespace balloon;
using detail::BroadPhase;
using detail::CandidatePairs;
using detail::ContactMesh;
using Clock = std::chrono::steady_clock;

namespace {

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

Vertices jittered(const Vertices& V, double amplitude, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  Vertices X = V;
  for (Eigen::Index i = 0; i < X.rows(); ++i)
    for (int k = 0; k < 3; ++k) X(i, k) += u(rng);
  return X;
}

const char* only = nullptr;  // argv[3]: run only this mode

template <class Run>
void row(const char* mode, int level, const TriMesh& s, int repeats, Run run) {
  if (only && std::strcmp(only, mode) != 0) return;
  std::mt19937 rng(1);
  BroadPhase bp;
  bp.set_brute_force_below(0);
  CandidatePairs out;
  auto t0 = Clock::now();
  run(bp, s.V(), false, out);
  const double first = ms_since(t0);
  std::vector<double> refit, brute;
  for (int r = 0; r < repeats; ++r) {
    const Vertices X = jittered(s.V(), 1e-4, rng);
    t0 = Clock::now();
    run(bp, X, false, out);
    refit.push_back(ms_since(t0));
  }
  const size_t pairs = out.size();
  const int brute_repeats = level >= 5 ? 1 : repeats;
  for (int r = 0; r < brute_repeats; ++r) {
    t0 = Clock::now();
    run(bp, s.V(), true, out);
    brute.push_back(ms_since(t0));
  }
  std::printf("%-5s %5d %7d %7d %10.3f %10.3f %10.3f %9zu %10ld %6ld %6ld\n", mode, level,
              static_cast<int>(s.V().rows()), s.num_faces(), first, median(refit), median(brute),
              pairs, bp.stats().reported / (repeats + 1), bp.stats().builds, bp.stats().refits);
}

}  // namespace

int main(int argc, char** argv) {
  const int max_level = argc > 1 ? std::atoi(argv[1]) : 5;
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 5;
  only = argc > 3 ? argv[3] : nullptr;
  const double inflation = 0.005;
  std::printf("%-5s %5s %7s %7s %10s %10s %10s %9s %10s %6s %6s\n", "mode", "level", "#V", "#F",
              "first_ms", "refit_ms", "brute_ms", "pairs", "reported", "builds", "refits");
  for (int level = 0; level <= max_level; ++level) {
    const TriMesh s = icosphere(level, 1.0);
    Vertices other = s.V();
    other.col(0).array() += 2.01;
    const ContactMesh B{&other, nullptr, &s.F(), &s.edges()};
    row("pair", level, s, repeats,
        [&](BroadPhase& bp, const Vertices& X, bool brute, CandidatePairs& out) {
          const ContactMesh A{&X, nullptr, &s.F(), &s.edges()};
          if (brute)
            detail::brute_force_candidates(A, B, inflation, out);
          else
            bp.candidates(A, B, inflation, out);
        });
    row("round", level, s, repeats,
        [&](BroadPhase& bp, const Vertices& X, bool brute, CandidatePairs& out) {
          const ContactMesh A{&X, nullptr, &s.F(), &s.edges()};
          if (brute)
            detail::brute_force_self_candidates(A, inflation, out);
          else
            bp.self_candidates(A, inflation, out);
        });
    row("flat", level, s, repeats,
        [&](BroadPhase& bp, const Vertices& X, bool brute, CandidatePairs& out) {
          Vertices flat = X;
          flat.col(2) *= 0.002;
          const ContactMesh A{&flat, nullptr, &s.F(), &s.edges()};
          if (brute)
            detail::brute_force_self_candidates(A, inflation, out);
          else
            bp.self_candidates(A, inflation, out);
        });
  }
  return 0;
}
