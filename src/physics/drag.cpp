#include "balloon/physics/drag.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "balloon/geometry/measures.hpp"

namespace balloon {
namespace {
constexpr double kPi = 3.14159265358979323846;

class SphereArea : public DragAreaMethod {
 public:
  std::string name() const override { return "sphere"; }
  double area(const Vertices& X, const Faces& F, const Eigen::Vector3d&) override {
    return equal_volume_sphere_area(enclosed_volume(X, F));
  }
};

class ProjectionArea : public DragAreaMethod {
 public:
  std::string name() const override { return "projection"; }
  double area(const Vertices& X, const Faces& F, const Eigen::Vector3d& dir) override {
    return face_projection_area(X, F, dir);
  }
};
}  // namespace

double equal_volume_sphere_area(double volume) {
  const double r = std::cbrt(3.0 * std::max(volume, 0.0) / (4.0 * kPi));
  return kPi * r * r;
}

double face_projection_area(const Vertices& X, const Faces& F, const Eigen::Vector3d& dir) {
  double twice = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = X.row(F(f, 0)).transpose();
    const Eigen::Vector3d n2 = (X.row(F(f, 1)).transpose() - a).cross(X.row(F(f, 2)).transpose() - a);
    twice += std::abs(n2.dot(dir));
  }
  return 0.25 * twice;  // ½ Σ A_f |n·d|, with A_f n_f = ½ n2
}

std::unique_ptr<DragAreaMethod> make_sphere_area() { return std::make_unique<SphereArea>(); }
std::unique_ptr<DragAreaMethod> make_projection_area() { return std::make_unique<ProjectionArea>(); }

}  // namespace balloon
