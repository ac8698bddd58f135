#pragma once
/// \file membrane_pass.hpp
/// Internal: the membrane's face pass, the hot loop of every integrator with a membrane
/// (membrane.hpp has the element it sums).

#include <Eigen/Core>
#include <vector>

#include "balloon/physics/membrane.hpp"

namespace balloon {

/// What one pass over the membrane's faces says: its energy and the largest principal stretch
/// of a triangle (popping watches it) and where.
struct MembraneSurvey {
  double energy = 0;
  double max_stretch = 0;
  int max_stretch_face = -1;
};

/// The faces [begin, end) of F (#F by 3) at X (#V by 3): adds `factor` times the gradient of
/// Σ_f H0 A0 W to out (#V by 3; factor −1 gives the forces) and surveys them. The hot loop of
/// every integrator with a membrane (ranges run on separate threads into separate buffers).
MembraneSurvey membrane_pass(const MembraneMaterial& material, const std::vector<MembraneRest>& rest,
                             const Faces& F, const Vertices& X, Eigen::Index begin, Eigen::Index end,
                             double factor, Vertices& out);

/// Combines the survey of a later range of faces into `into` (energies add; the earlier face
/// keeps a tied maximum).
void merge_survey(MembraneSurvey& into, const MembraneSurvey& later);

}  // namespace balloon
