#pragma once
/// \file contact.hpp
/// Static colliders and the barrier contact of the implicit step.
///
/// Contact is a smooth barrier potential on the distance d between surfaces, as in Incremental
/// Potential Contact (Li et al. 2020): for 0 < d < d̂
///   b(d) = −κ (d − d̂)² ln(d / d̂),
/// zero beyond d̂ and +∞ at d ≤ 0, added to the implicit step's incremental potential for every
/// vertex near a plane (point–plane distance). Newton's line search starts from the largest step
/// along which a continuous collision check finds no vertex closer to a plane than a tenth of
/// its distance at the step's start, so no step crosses a surface, whatever dt. Against meshes
/// (colliders, other bodies, itself) the barrier acts on point–triangle and edge–edge distances
/// (edge–edge mollified where the edges are nearly parallel), the pairs found by an Embree broad
/// phase over each Newton step's sweep, the collision check additive CCD (Li et al. 2021). Friction
/// is Coulomb's, lagged (IPC): each contact's normal force λ = |b'(d)| and its tangent plane are
/// taken at the step's start, and the friction is the dissipation potential
///   D = μ λ f₀(|u_T|),   u_T = (I − n nᵀ)(x − x_n),
/// with f₀ IPC's smoothed |·| (f₀′ = f₁, f₁(y) = 2y/ε − y²/ε² below ε = ε_v h, 1 above): kinetic
/// Coulomb friction μ λ against the slip above the slip speed ε_v, a stiff linear one below.
/// Only the implicit integrators (implicit_euler, bdf2) take contact: an explicit step has no
/// line search to keep it from crossing a surface.

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "balloon/geometry/tri_mesh.hpp"

namespace balloon {

/// An infinite plane (floor, ceiling, wall). The free side is the one `normal` points into;
/// envelopes must start there.
struct PlaneCollider {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    ///< a point of the plane, m
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< unit normal into the free side
  double friction = 0.0;                              ///< Coulomb μ (≥ 0)
  std::string name;                                   ///< for messages and the summary
};

/// A static triangle mesh (a box, an obstacle, a room): open or closed, touched on either side.
/// Envelopes must start clear of it.
struct MeshCollider {
  std::string name;
  Vertices V;             ///< #V by 3, m
  Faces F;                ///< #F by 3
  double friction = 0.0;  ///< Coulomb μ (≥ 0)
};

/// The barrier's settings.
struct ContactOptions {
  /// d̂, m: the barrier acts on gaps below it. 0 (the default) takes 1e-3 of the envelope's
  /// rest bounding-box diagonal.
  double distance = 0.0;
  /// κ, N/m. 0 (the default) takes κ = 10 m_total g / (#V · 1.19 d̂): the force at which a tenth
  /// of the vertices carry the balloon's weight at a gap of d̂/2 (b'(d̂/2) = −1.19 κ d̂).
  double stiffness = 0.0;
  /// ε_v, m/s: friction is smoothed below this slip speed.
  double friction_velocity = 1e-3;
  /// Contact of an envelope with itself (point–triangle and edge–edge pairs that share no
  /// vertex), so a crumpling, popped envelope does not pass through itself.
  bool self = true;
  /// Contact between the bodies of a world (World), so no step crosses another body.
  bool bodies = true;
  /// How bodies that touch are solved (World::enable_body_contact): `joint`, in one implicit step,
  /// so a collision shares momentum; or `staggered`, one after the other, each against the
  /// others as they stand: cheaper (the box scene's first second at 0.41 of the joint cost, the bouquet's at 0.71),
  /// keeps them apart and gets resting contact right, but a moving body rebounds from a resting
  /// one as from a wall.
  bool body_joint = true;
  /// Coulomb μ between envelopes (self and body–body contact).
  double body_friction = 0.0;
};

/// Everything an envelope can touch besides other envelopes.
struct Colliders {
  std::vector<PlaneCollider> planes;
  std::vector<MeshCollider> meshes;
  ContactOptions options;
  bool empty() const { return planes.empty() && meshes.empty(); }
  std::size_t size() const { return planes.size() + meshes.size(); }
};

/// What contact did, for the summary.
struct ContactReport {
  /// Per collider (the planes, then the meshes): the force its contacts put on the envelope at
  /// the end of the last step, N (barrier and friction).
  std::vector<Eigen::Vector3d> force;
  /// The smallest distance between surfaces seen at the end of any step (and at the start), m:
  /// the envelope's vertices to each plane exactly, and every point–triangle and edge–edge pair
  /// within d̂ (meshes, other bodies, itself); +∞ while nothing came within d̂ of a mesh and there
  /// is no plane.
  double min_distance = std::numeric_limits<double>::infinity();
  /// The d̂ and κ in use.
  double distance = 0.0, stiffness = 0.0;
  /// Vertices within d̂ of a collider at the end of the last step.
  int active = 0;
};

/// Checks colliders (unit-length normals are made so; a zero normal, a negative or non-finite
/// friction, a mesh with no faces or a bad index or coordinate, or a non-positive d̂, κ or ε_v
/// throws InvalidInput naming the collider).
void validate_colliders(Colliders& colliders);

}  // namespace balloon
