#include "physics/barrier.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "balloon/errors.hpp"
#include "balloon/physics/contact.hpp"

namespace balloon {

void validate_colliders(Colliders& colliders) {
  for (std::size_t c = 0; c < colliders.planes.size(); ++c) {
    PlaneCollider& p = colliders.planes[c];
    const std::string who =
        "collider " + std::to_string(c) + (p.name.empty() ? "" : " ('" + p.name + "')");
    if (!p.point.allFinite()) throw InvalidInput(who + ": the plane's point is not finite");
    const double len = p.normal.norm();
    if (!(len > 0) || !std::isfinite(len))
      throw InvalidInput(
          who +
          ": the plane's normal must be a non-zero, finite vector (the free side's direction)");
    p.normal /= len;
    if (!(p.friction >= 0) || !std::isfinite(p.friction))
      throw InvalidInput(who + ": friction must be a finite Coulomb coefficient >= 0");
  }
  for (std::size_t m = 0; m < colliders.meshes.size(); ++m) {
    const MeshCollider& c = colliders.meshes[m];
    const std::string who = "collider " + std::to_string(colliders.planes.size() + m) +
                            (c.name.empty() ? "" : " ('" + c.name + "')");
    if (c.F.rows() == 0) throw InvalidInput(who + ": the mesh has no faces");
    if (!c.V.allFinite())
      throw InvalidInput(who + ": the mesh has a coordinate that is not finite");
    if (c.F.minCoeff() < 0 || c.F.maxCoeff() >= c.V.rows())
      throw InvalidInput(who + ": a face names a vertex the mesh does not have");
    if (!(c.friction >= 0) || !std::isfinite(c.friction))
      throw InvalidInput(who + ": friction must be a finite Coulomb coefficient >= 0");
  }
  const ContactOptions& o = colliders.options;
  if (!(o.body_friction >= 0) || !std::isfinite(o.body_friction))
    throw InvalidInput("contact.body_friction must be a finite Coulomb coefficient >= 0");
  if (!(o.distance >= 0) || !std::isfinite(o.distance))
    throw InvalidInput(
        "contact.distance must be a finite gap in metres > 0 (or 0 for the default)");
  if (!(o.stiffness >= 0) || !std::isfinite(o.stiffness))
    throw InvalidInput(
        "contact.stiffness must be a finite barrier stiffness in N/m > 0 (or 0 for the default)");
  if (!(o.friction_velocity > 0) || !std::isfinite(o.friction_velocity))
    throw InvalidInput("contact.friction_velocity must be a finite slip speed in m/s > 0");
}

namespace detail {

double plane_barrier(double d, double d_hat) {
  if (d >= d_hat) return 0.0;
  if (!(d > 0)) return std::numeric_limits<double>::infinity();
  const double g = d - d_hat;
  return -g * g * std::log(d / d_hat);
}

double plane_barrier_first(double d, double d_hat) {
  if (d >= d_hat || !(d > 0)) return 0.0;
  const double g = d - d_hat;
  return -2.0 * g * std::log(d / d_hat) - g * g / d;
}

double plane_barrier_second(double d, double d_hat) {
  if (d >= d_hat || !(d > 0)) return 0.0;
  const double g = d - d_hat;
  return -2.0 * std::log(d / d_hat) - 4.0 * g / d + g * g / (d * d);
}

double friction_f0(double y, double eps) {
  if (y >= eps) return y;
  return y * y / eps - y * y * y / (3.0 * eps * eps) + eps / 3.0;
}

double friction_f1(double y, double eps) {
  if (y >= eps) return 1.0;
  return 2.0 * y / eps - y * y / (eps * eps);
}

double friction_factor(double y, double eps) {
  return y >= eps ? 1.0 / y : 2.0 / eps - y / (eps * eps);
}

Eigen::Matrix3d friction_hessian(const Eigen::Matrix3d& T, const Eigen::Vector3d& u,
                                 double mu_lambda, double eps) {
  const double y = u.norm();
  if (y >= eps) {
    const Eigen::Vector3d uh = u / y;
    return (mu_lambda / y) * (T - uh * uh.transpose());
  }
  Eigen::Matrix3d H = (mu_lambda * (2.0 / eps - y / (eps * eps))) * T;
  if (y > 0) H -= (mu_lambda / (eps * eps * y)) * (u * u.transpose());
  return H;
}

}  // namespace detail
}  // namespace balloon
