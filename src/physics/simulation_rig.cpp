// Simulation's rig (tether.hpp): checking a rigging and laying out its particles and string
// segments for the implicit step (world_objective.hpp), and what it shows of them.
#include <cmath>
#include <string>

#include "balloon/errors.hpp"
#include "balloon/physics/simulation.hpp"
#include "balloon/physics/tether.hpp"
#include "physics/simulation_internal.hpp"

namespace balloon {

using detail::num;

void Simulation::set_rigging(Rigging rigging) {
  impl_->set_rigging(std::move(rigging));
}
const Rigging& Simulation::rigging() const {
  return impl_->rigging_;
}

std::vector<Eigen::Vector3d> Simulation::payload_positions() const {
  std::vector<Eigen::Vector3d> out;
  for (int row : impl_->payload_row_) out.emplace_back(impl_->P_.row(row).transpose());
  return out;
}

std::vector<Eigen::Vector3d> Simulation::payload_velocities() const {
  std::vector<Eigen::Vector3d> out;
  for (int row : impl_->payload_row_) out.emplace_back(impl_->PV_.row(row).transpose());
  return out;
}

std::vector<Vertices> Simulation::tether_polylines() const {
  const Impl& m = *impl_;
  const Eigen::Index nv = m.X_.rows();
  std::vector<Vertices> out;
  for (const std::vector<int>& nodes : m.tether_nodes_) {
    Vertices line(static_cast<Eigen::Index>(nodes.size()), 3);
    for (std::size_t k = 0; k < nodes.size(); ++k) {
      const int id = nodes[k];
      line.row(static_cast<Eigen::Index>(k)) =
          id < 0 ? m.rig_.anchors.row(-1 - id) : (id < nv ? m.X_.row(id) : m.P_.row(id - nv));
    }
    out.push_back(line);
  }
  return out;
}

std::vector<double> Simulation::tether_tensions() const {
  std::vector<double> out;
  const std::vector<Vertices> lines = tether_polylines();
  for (std::size_t t = 0; t < lines.size(); ++t) {
    const Tether& th = impl_->rigging_.tethers[t];
    out.push_back(detail::first_segment_tension(lines[t], th.length, th.stiffness));
  }
  return out;
}

void Simulation::Impl::set_rigging(Rigging r) {
  const Eigen::Index nv = X_.rows();
  auto fail = [](const std::string& who, const std::string& why) {
    throw InvalidInput(who + ": " + why);
  };
  if (!r.empty() && opt_.integrator != Integrator::ImplicitEuler)
    throw InvalidInput(
        "tethers and payloads need solver.integrator implicit_euler (they are solved with the "
        "envelope "
        "in its backward Euler step), not " +
        integrator_name(opt_.integrator));
  std::vector<int> held(r.payloads.size(), 0);
  for (std::size_t p = 0; p < r.payloads.size(); ++p) {
    const Payload& y = r.payloads[p];
    const std::string who =
        "payload " + std::to_string(p) + (y.name.empty() ? "" : " ('" + y.name + "')");
    if (!(y.mass > 0) || !std::isfinite(y.mass))
      fail(who, "mass must be a finite number of kg > 0, got " + num(y.mass));
    if (!(y.drag_coefficient >= 0) || !std::isfinite(y.drag_coefficient))
      fail(who, "cd must be finite and >= 0");
    if (!(y.area >= 0) || !std::isfinite(y.area))
      fail(who, "area must be a finite number of m^2 >= 0");
    if (!y.position.allFinite()) fail(who, "position must be finite");
  }
  for (std::size_t t = 0; t < r.tethers.size(); ++t) {
    const Tether& th = r.tethers[t];
    const std::string who =
        "tether " + std::to_string(t) + (th.name.empty() ? "" : " ('" + th.name + "')");
    if (th.vertex < 0 || th.vertex >= nv)
      fail(who, "vertex " + std::to_string(th.vertex) + " is not a vertex of the envelope (0.." +
                    std::to_string(nv - 1) + ")");
    if (!(th.length > 0) || !std::isfinite(th.length))
      fail(who, "length must be a finite number of m > 0, got " + num(th.length));
    if (!(th.stiffness > 0) || !std::isfinite(th.stiffness))
      fail(who, "stiffness must be a finite number of N/m > 0, got " + num(th.stiffness));
    if (!(th.mass >= 0) || !std::isfinite(th.mass))
      fail(who, "mass must be a finite number of kg >= 0, got " + num(th.mass));
    if (th.segments < 1)
      fail(who, "segments must be at least 1, got " + std::to_string(th.segments));
    if (th.mass > 0 && th.segments < 2)
      fail(who,
           "a string with mass needs segments >= 2 (its mass sits on the joints between segments)");
    if (th.to == Tether::End::Payload) {
      if (th.payload < 0 || th.payload >= static_cast<int>(r.payloads.size()))
        fail(who, "payload " + std::to_string(th.payload) + " does not exist (the body has " +
                      std::to_string(r.payloads.size()) + " payloads)");
      held[static_cast<std::size_t>(th.payload)] = 1;
    } else if (!th.anchor.allFinite()) {
      fail(who, "the anchor must be finite");
    }
  }
  for (std::size_t p = 0; p < held.size(); ++p)
    if (!held[p])
      fail("payload " + std::to_string(p),
           "no tether holds it: tie it to the envelope with a tether {\"to\": {\"payload\": " +
               std::to_string(p) + "}}");
  // particles: the payloads, then each massive tether's n − 1 joints; segments between the
  // unknowns' rows (nv + particle) and anchors (−1 − a)
  detail::StepRig rig;
  const Eigen::Index np_payloads = static_cast<Eigen::Index>(r.payloads.size());
  Eigen::Index joints = 0;
  for (const Tether& th : r.tethers)
    if (th.mass > 0) joints += th.segments - 1;
  const Eigen::Index np = np_payloads + joints;
  rig.mass.resize(np);
  rig.drag.setZero(np);
  P_.resize(np, 3);
  PV_.setZero(np, 3);
  payload_row_.clear();
  for (Eigen::Index p = 0; p < np_payloads; ++p) {
    rig.mass(p) = r.payloads[static_cast<std::size_t>(p)].mass;
    P_.row(p) = r.payloads[static_cast<std::size_t>(p)].position.transpose();
    payload_row_.push_back(static_cast<int>(p));
  }
  rig.anchors.resize(0, 3);
  tether_nodes_.clear();
  Eigen::Index next = np_payloads;
  for (const Tether& th : r.tethers) {
    int end = 0;
    Eigen::Vector3d end_x;
    if (th.to == Tether::End::Payload) {
      end = static_cast<int>(nv + th.payload);
      end_x = r.payloads[static_cast<std::size_t>(th.payload)].position;
    } else {
      rig.anchors.conservativeResize(rig.anchors.rows() + 1, 3);
      rig.anchors.row(rig.anchors.rows() - 1) = th.anchor.transpose();
      end = static_cast<int>(-rig.anchors.rows());
      end_x = th.anchor;
    }
    const Eigen::Vector3d start_x = X_.row(th.vertex).transpose();
    std::vector<int> nodes{th.vertex};
    if (th.mass > 0) {
      for (int k = 1; k < th.segments; ++k) {
        rig.mass(next) = th.mass / (th.segments - 1);
        P_.row(next) =
            (start_x + (end_x - start_x) * (static_cast<double>(k) / th.segments)).transpose();
        nodes.push_back(static_cast<int>(nv + next));
        ++next;
      }
    }
    nodes.push_back(end);
    const int pieces = static_cast<int>(nodes.size()) - 1;
    for (int k = 0; k < pieces; ++k)
      rig.segments.push_back({nodes[static_cast<std::size_t>(k)],
                              nodes[static_cast<std::size_t>(k) + 1], th.length / pieces,
                              th.stiffness * pieces});
    tether_nodes_.push_back(nodes);
  }
  rig_ = std::move(rig);
  rigging_ = std::move(r);
}

}  // namespace balloon
