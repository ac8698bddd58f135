// The contact scenes (scenes/bouquet.json, scenes/box_pour.json) and a crumpling popped envelope:
// in every sampled state no two envelopes intersect, none intersects itself and none the box, by
// CGAL's self-intersection test on all bodies (and the box) of the state as one soup; the smallest
// distance stays positive. A control run of the box with body contact off must show CGAL
// intersections, so the check can fail. At rest the box carries the balloons' weight less their
// buoyancy (computed here from masses, moles and measured volumes) within 1%.
#include <unistd.h>
#include <catch2/catch.hpp>
#include <filesystem>
#include <cmath>
#include <string>
#include <vector>

#include "balloon/geometry/measures.hpp"
#include "balloon/geometry/validation.hpp"
#include "balloon/io/rig_output.hpp"
#include "balloon/io/runner.hpp"
#include "balloon/io/scene.hpp"

using namespace balloon;

namespace {

/// All bodies of the world (and the colliders' meshes) as one soup.
void soup(const World& w, const Colliders& colliders, Vertices& V, Faces& F) {
  Eigen::Index nv = 0, nf = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    nv += w.body(i).positions().rows();
    nf += w.body(i).envelope().rest.F().rows();
  }
  for (const MeshCollider& m : colliders.meshes) {
    nv += m.V.rows();
    nf += m.F.rows();
  }
  V.resize(nv, 3);
  F.resize(nf, 3);
  Eigen::Index v0 = 0, f0 = 0;
  auto add = [&](const Vertices& X, const Faces& T) {
    V.middleRows(v0, X.rows()) = X;
    F.middleRows(f0, T.rows()) = T.array() + static_cast<int>(v0);
    v0 += X.rows();
    f0 += T.rows();
  };
  for (std::size_t i = 0; i < w.size(); ++i)
    add(w.body(i).positions(), w.body(i).envelope().rest.F());
  for (const MeshCollider& m : colliders.meshes) add(m.V, m.F);
}

long intersecting_pairs(const World& w, const Colliders& colliders) {
  Vertices V;
  Faces F;
  soup(w, colliders, V, F);
  const ValidationReport r = validate(V, F);
  REQUIRE(r.self_intersections_checked());
  return r.self_intersecting_pairs;
}

/// Runs `steps` steps, checking the soup every `every` steps; returns the worst count seen.
long run_checked(World& w, const Colliders& colliders, int steps, int every, double* smallest) {
  long worst = intersecting_pairs(w, colliders);
  for (int n = 1; n <= steps; ++n) {
    w.step();
    if (n % every == 0) worst = std::max(worst, intersecting_pairs(w, colliders));
    for (std::size_t i = 0; i < w.size(); ++i)
      *smallest = std::min(*smallest, w.body(i).contact_report().min_distance);
  }
  return worst;
}

Scene scene_file(const std::string& name) {
  return load_scene(std::string(BALLOON_SOURCE_DIR) + "/scenes/" + name);
}

}  // namespace

TEST_CASE(
    "The bouquet in a gusting wind: no envelope ever intersects another or itself and the gap "
    "stays positive",
    "[contact][scenes]") {
  const Scene scene = scene_file("bouquet.json");
  REQUIRE(scene.bodies.size() == 7);
  World w = make_scene_world(scene);
  REQUIRE(w.body_contact());
  double smallest = 1e300;
  const long worst = run_checked(w, Colliders{}, 200, 10, &smallest);
  CHECK(worst == 0);
  INFO("smallest gap " << smallest << " m");
  CHECK(smallest > 0);
  CHECK(smallest < w.body(0).contact_report().distance);  // the balloons did touch
  // the strings hold them: every balloon within its string's reach of the anchor
  for (std::size_t i = 0; i < w.size(); ++i) {
    const Vertices line = w.body(i).tether_polylines().at(0);
    CHECK((line.row(0) - line.row(line.rows() - 1)).norm() <
          1.01 * scene.tethers[i].tether.length + 0.01);
  }
}

TEST_CASE(
    "A chain of three balloons tied one to the next leans downwind and its strings between bodies "
    "hold and are written beside the frames",
    "[contact][scenes][tether]") {
  Scene scene = scene_file("chain.json");
  REQUIRE(scene.bodies.size() == 3);
  REQUIRE(scene.tethers.size() == 1);       // the lowest balloon to the ground
  REQUIRE(scene.body_tethers.size() == 2);  // and each balloon to the top of the one below
  World w = make_scene_world(scene);
  REQUIRE(w.body_tethers().size() == 2);
  double smallest = 1e300;
  CHECK(run_checked(w, Colliders{}, 200, 20, &smallest) == 0);
  // the strings between bodies run from one balloon's bottom to the next one's top, are no
  // longer than they stretch to, and pull (each carries the lift of the balloons above it)
  const std::vector<Vertices> lines = w.body_tether_polylines();
  REQUIRE(lines.size() == 2);
  const std::vector<double> tension = w.body_tether_tensions();
  for (std::size_t t = 0; t < 2; ++t) {
    const BodyTether& bt = w.body_tethers()[t];
    REQUIRE(lines[t].rows() == 4);  // 3 segments
    CHECK(lines[t].row(0) == w.body(static_cast<std::size_t>(bt.a)).positions().row(bt.vertex_a));
    CHECK(lines[t].row(3) == w.body(static_cast<std::size_t>(bt.b)).positions().row(bt.vertex_b));
    double along = 0;
    for (Eigen::Index k = 1; k < 4; ++k) along += (lines[t].row(k) - lines[t].row(k - 1)).norm();
    INFO("string " << t << ": " << along << " m along, tension " << tension[t] << " N");
    CHECK(along < 1.02 * bt.length);
    CHECK(tension[t] > 0);
  }
  CHECK(tension[0] > tension[1]);  // the lower string holds two balloons, the upper one
  // downwind and up, each balloon beyond the one below
  for (std::size_t i = 1; i < 3; ++i) {
    CHECK(w.body(i).diagnostics().centroid.x() > w.body(i - 1).diagnostics().centroid.x());
    CHECK(w.body(i).diagnostics().centroid.z() > w.body(i - 1).diagnostics().centroid.z());
  }
  CHECK(w.body(0).diagnostics().centroid.x() > 0.05);
  // a short run writes every string of the frame beside it: the one to the ground (2 points)
  // and the two between bodies (4 points each)
  scene.duration = 0.05;
  RunOptions o;
  o.out_dir = (std::filesystem::temp_directory_path() / ("balloon_chain_" + std::to_string(::getpid()))).string();
  (void)run_scene(scene, o);
  const std::vector<Vertices> back = read_tethers_obj(o.out_dir + "/frame_000000_tethers.obj");
  REQUIRE(back.size() == 3);
  CHECK(back[0].rows() == 2);
  CHECK(back[1].rows() == 4);
  CHECK(back[2].rows() == 4);
  std::filesystem::remove_all(o.out_dir);
}

TEST_CASE("Two balloons lift one payload held by both: it is the world's and it rises with them",
          "[contact][scenes][tether]") {
  const Scene scene = scene_file("pair_lift.json");
  REQUIRE(scene.bodies.size() == 2);
  CHECK(scene.tethers.empty());             // both strings hold the shared payload:
  REQUIRE(scene.body_tethers.size() == 2);  // they are the world's
  CHECK(scene_to_json(parse_scene(scene_to_json(scene), "again.json")) == scene_to_json(scene));
  World w = make_scene_world(scene);
  REQUIRE(w.payloads().size() == 1);
  CHECK(w.body(0).rigging().payloads.empty());
  const double z0 = w.payload_positions().at(0).z();
  double smallest = 1e300;
  CHECK(run_checked(w, Colliders{}, 150, 25, &smallest) == 0);
  CHECK(smallest > 0);
  const Eigen::Vector3d y = w.payload_positions().at(0);
  INFO("the card rose from " << z0 << " to " << y.z() << " m, at " << w.payload_velocities().at(0).transpose() << " m/s");
  CHECK(y.z() > z0 + 1.0);
  const std::vector<Vertices> lines = w.body_tether_polylines();
  REQUIRE(lines.size() == 2);
  for (std::size_t t = 0; t < 2; ++t) {
    CHECK(lines[t].row(lines[t].rows() - 1) == y.transpose());  // both end at the card
    CHECK((lines[t].row(0) - lines[t].row(1)).norm() < 1.02 * w.body_tethers()[t].length);
  }
  // below both balloons, between them
  CHECK(y.z() < std::min(w.body(0).diagnostics().centroid.z(), w.body(1).diagnostics().centroid.z()));
}

TEST_CASE(
    "Balloons poured into a box never intersect each other or the box and the box carries their "
    "net weight",
    "[contact][scenes]") {
  const Scene scene = scene_file("box_pour.json");
  const Colliders box = scene_colliders(scene);
  REQUIRE(box.meshes.size() == 1);
  World w = make_scene_world(scene);
  double smallest = 1e300;
  // (solved together, the balloons pass momentum on as they meet and the pile settles at about
  // 4.1 s: the rate of momentum change below was 0.06 N at 3 s, 0.003 N at 4.1 s, 1e-4 N at 4.5 s)
  const long worst = run_checked(w, box, 450, 15, &smallest);
  CHECK(worst == 0);
  CHECK(smallest > 0);
  // settled (the pile's momentum hardly changes over a step): the box's force on the balloons
  // is their weight less their buoyancy
  auto momentum = [&] {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < w.size(); ++i) p += w.body(i).diagnostics().momentum;
    return p;
  };
  const Eigen::Vector3d p0 = momentum();
  w.step();
  const Eigen::Vector3d rate = (momentum() - p0) / scene.solver.dt;  // N
  double net = 0, force = 0;
  const double g = kStandardGravity, rho = scene.environment.ambient.constant.density;
  for (std::size_t i = 0; i < w.size(); ++i) {
    const Simulation& b = w.body(i);
    const double V = enclosed_volume(b.positions(), b.envelope().rest.F());
    net += (b.envelope().total_mass + b.gas().moles * b.gas().molar_mass) * g - rho * V * g;
    force += b.contact_report().force.at(0).z();
  }
  INFO("box force " << force << " N, net weight " << net << " N, rate of momentum change "
                    << rate.transpose() << " N");
  REQUIRE(rate.norm() < 0.01 * net);
  CHECK(force == Approx(net).epsilon(0.01));
}

TEST_CASE(
    "The intersection check can fail: without body contact the poured balloons pass through each "
    "other",
    "[contact][scenes]") {
  Scene scene = scene_file("box_pour.json");
  scene.colliders.options.bodies = false;
  const Colliders box = scene_colliders(scene);
  World w = make_scene_world(scene);
  REQUIRE_FALSE(w.body_contact());
  double smallest = 1e300;
  const long worst = run_checked(w, box, 100, 10, &smallest);
  CHECK(worst > 0);
}

TEST_CASE(
    "A popped envelope crumpling on a floor never passes through itself with self contact and does "
    "without",
    "[contact][scenes]") {
  // Popped at once (pop_stretch just above the fill's stretch), the soft envelope falls onto the
  // floor and folds flat under its own weight (to a sixteenth of its volume in the second).
  // CGAL's self-intersection test on the envelope every 5 steps: none with self contact; the
  // control without it must find some, so the check can fail.
  const std::string text = R"({"name": "crumple",
    "envelope": {"mesh": "icosphere:2", "radius": 0.15, "mass": 0.05, "position": [0, 0, 0.152]},
    "material": {"k": 4, "edge_damping": 0.002, "pop_stretch": 1.001},
    "gas": {"inflow": 0, "fill": {"overpressure": 2000}},
    "world": {"buoyancy": false},
    "colliders": [{"name": "floor", "plane": {"point": [0, 0, 0], "normal": [0, 0, 1]}, "friction": 0.5}],
    "solver": {"integrator": "implicit_euler", "dt": 0.01, "duration": 1.0, "after_pop": "continue"}})";
  auto worst = [&](bool self) {
    Scene scene = parse_scene(text, "crumple.json");
    scene.colliders.options.self = self;
    World w = make_scene_world(scene);
    double smallest = 1e300;
    long bad = 0;
    for (int n = 1; n <= 100; ++n) {
      w.step();
      if (n % 5 == 0) bad = std::max(bad, intersecting_pairs(w, Colliders{}));
      smallest = std::min(smallest, w.body(0).contact_report().min_distance);
    }
    REQUIRE(w.body(0).popped());
    CHECK(smallest > 0);
    return bad;
  };
  CHECK(worst(true) == 0);
  CHECK(worst(false) > 0);
}
