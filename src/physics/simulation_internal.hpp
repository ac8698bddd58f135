#pragma once
/// \file simulation_internal.hpp
/// Internal to the Simulation's translation units (simulation.cpp: state, steps, checks;
/// explicit_step.cpp: the fused explicit integrators; implicit_step.cpp: backward Euler).

#include <cstdio>
#include <string>
#include <utility>

#include "balloon/physics/simulation.hpp"
#include "physics/implicit_objective.hpp"

namespace balloon {
namespace detail {

inline std::string num(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", x);
  return b;
}

/// The c-th of `chunks` equal ranges of [0, n).
inline std::pair<Eigen::Index, Eigen::Index> chunk_range(Eigen::Index n, int c, int chunks) {
  return {n * c / chunks, n * (c + 1) / chunks};
}

}  // namespace detail

/// What the implicit step keeps between steps: the objective's caches and Newton's buffers.
struct Simulation::ImplicitWorkspace {
  ImplicitObjective objective;
  NewtonWorkspace newton;
  Vertices x_tilde, X;
  // the last step's check: volume at X_ (valid while steps_state_ == volume_state), finiteness,
  // kinetic energy relative to the centroid
  double volume = 0, internal = 0;
  long volume_state = -1;
  bool finite = true;
  double scale = 0;      // force_scale() at the last refresh
  long substeps = 0;     // implicit substeps taken
  long scale_step = -1;  // the substep it was computed at (-1: refresh at the next one)
  bool scale_popped = false;
  double floor = -1;  // k L0 of the stiffest spring
};

}  // namespace balloon
