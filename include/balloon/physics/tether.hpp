#pragma once
/// \file tether.hpp
/// Strings and payloads: what a balloon is tied to.
///
/// A tether ties an envelope vertex to a fixed anchor or to a payload. It is a chain of
/// `segments` tension-only springs (a string pulls, never pushes): a segment of rest length
/// L/n and stiffness n k (so the whole string has stiffness k) has energy ½ n k (ℓ − L/n)² when
/// stretched (ℓ > L/n) and none when slack. A string with mass m has n − 1 joints of mass
/// m/(n − 1) each, with gravity; a massless string (m = 0) is one segment whatever n (its
/// joints would sit on the straight line between its ends). A payload is a point mass with
/// gravity and its own drag −½ C_d ρ_air A |u| u (u = velocity − wind; no buoyancy). Strings,
/// joints and payloads are unknowns of the body's implicit step, solved with its envelope, so a
/// stiff string is as stable as the rubber. Several tethers may share an anchor (a bouquet, each
/// body with its own tether) or a payload of the same body.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "balloon/geometry/tri_mesh.hpp"

namespace balloon {

/// A point mass hanging from one or more tethers.
struct Payload {
  std::string name;
  double mass = 0.1;                                   ///< kg (> 0)
  double drag_coefficient = 0.0;                       ///< C_d (≥ 0)
  double area = 0.0;                                   ///< A, m² (≥ 0): its drag area
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< at the start, m
};

struct Tether {
  std::string name;
  int vertex = 0;  ///< the envelope vertex it is tied to
  enum class End { Anchor, Payload } to = End::Anchor;
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();  ///< End::Anchor: the fixed point, m
  int payload = -1;                                  ///< End::Payload: index into Rigging::payloads
  double length = 1.0;                               ///< rest length L, m (> 0)
  double mass = 0.0;                                 ///< kg (≥ 0; > 0 needs segments ≥ 2)
  int segments = 1;                                  ///< n ≥ 1
  double stiffness = 1000.0;                         ///< k of the whole string, N/m (> 0)
};

/// A body's strings and payloads.
struct Rigging {
  std::vector<Payload> payloads;
  std::vector<Tether> tethers;
  bool empty() const { return payloads.empty() && tethers.empty(); }
};

/// The lowest vertex of X (#V by 3) along `down` (a tether's "bottom" attachment). Throws
/// InvalidInput for an empty X or a zero `down`.
int lowest_vertex(const Vertices& X, const Eigen::Vector3d& down);

}  // namespace balloon
