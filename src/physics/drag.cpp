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
  double area(const Vertices&, const Faces&, const Eigen::Vector3d&, double volume) override {
    ++requests_;
    return equal_volume_sphere_area(volume);
  }
};

class ProjectionArea : public DragAreaMethod {
 public:
  std::string name() const override { return "projection"; }
  double area(const Vertices& X, const Faces& F, const Eigen::Vector3d& dir, double) override {
    ++requests_;
    return face_projection_area(X, F, dir);
  }
};

class SilhouetteArea : public DragAreaMethod {
 public:
  SilhouetteArea(const Faces& F, Eigen::Index nv, const SilhouetteOptions& o) : caster_(F, nv), options_(o) {}
  std::string name() const override { return "silhouette"; }
  double area(const Vertices& X, const Faces&, const Eigen::Vector3d& dir, double) override {
    ++requests_;
    return caster_.area(X, dir, options_).area;
  }

 private:
  SilhouetteCaster caster_;
  SilhouetteOptions options_;
};

class CachedArea : public DragAreaMethod {
 public:
  CachedArea(std::unique_ptr<DragAreaMethod> inner, double angle, double shape)
      : inner_(std::move(inner)), cos_angle_(std::cos(angle)), shape_(shape) {}
  std::string name() const override { return inner_->name(); }
  long evaluations() const override { return inner_->evaluations(); }
  double area(const Vertices& X, const Faces& F, const Eigen::Vector3d& dir, double volume) override {
    ++requests_;
    const Eigen::RowVector3d c = X.colwise().mean();
    bool fresh = last_X_.rows() != X.rows() || dir.dot(last_dir_) < cos_angle_;
    if (!fresh) {
      const double diag = (X.colwise().maxCoeff() - X.colwise().minCoeff()).norm();
      const double limit2 = std::pow(shape_ * diag, 2);
      for (Eigen::Index i = 0; i < X.rows() && !fresh; ++i)
        fresh = ((X.row(i) - c) - (last_X_.row(i) - last_c_)).squaredNorm() > limit2;
    }
    if (fresh) {
      last_area_ = inner_->area(X, F, dir, volume);
      last_X_ = X;
      last_c_ = c;
      last_dir_ = dir;
    }
    return last_area_;
  }

 private:
  std::unique_ptr<DragAreaMethod> inner_;
  double cos_angle_, shape_;
  Vertices last_X_;
  Eigen::RowVector3d last_c_ = Eigen::RowVector3d::Zero();
  Eigen::Vector3d last_dir_ = Eigen::Vector3d::Zero();
  double last_area_ = 0;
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

std::unique_ptr<DragAreaMethod> make_silhouette_area(const Faces& F, Eigen::Index num_vertices,
                                                     const SilhouetteOptions& options) {
  return std::make_unique<SilhouetteArea>(F, num_vertices, options);
}

std::unique_ptr<DragAreaMethod> make_cached_area(std::unique_ptr<DragAreaMethod> inner,
                                                 double angle_tolerance, double shape_tolerance) {
  return std::make_unique<CachedArea>(std::move(inner), angle_tolerance, shape_tolerance);
}

}  // namespace balloon
