// Tethers and payloads (tether.hpp): the free functions. Simulation's rig (checking a rigging,
// laying out its particles and segments) is in simulation_rig.cpp.
#include "balloon/physics/tether.hpp"

#include "balloon/errors.hpp"

namespace balloon {
int lowest_vertex(const Vertices& X, const Eigen::Vector3d& down) {
  if (X.rows() == 0) throw InvalidInput("lowest_vertex: the mesh has no vertices");
  if (!(down.norm() > 0)) throw InvalidInput("lowest_vertex: 'down' must be a non-zero direction");
  Eigen::Index best = 0;
  double deepest = -1e300;
  for (Eigen::Index i = 0; i < X.rows(); ++i) {
    const double d = X.row(i).dot(down);
    if (d > deepest) {
      deepest = d;
      best = i;
    }
  }
  return static_cast<int>(best);
}

}  // namespace balloon
