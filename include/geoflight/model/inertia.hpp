#pragma once
// The inertia tensor J (body, kg m^2) as the per-step code uses it: J v and J^-1 v. Most
// vehicles have a diagonal J (the ArDrone's is); for those both products are three
// multiplications instead of a full 3x3 product. Chosen once, at construction.

#include <Eigen/Core>
#include <Eigen/LU>

namespace geoflight::model {

class Inertia {
 public:
  Inertia() = default;
  /// `J` must be invertible (QuadrotorParams::check tests that it is symmetric positive definite).
  explicit Inertia(const Eigen::Matrix3d& J)
      : J_(J), J_inv_(J.inverse()), diagonal_(J.isDiagonal(0.0)), d_(J.diagonal()), d_inv_(J_inv_.diagonal()) {}

  Eigen::Vector3d times(const Eigen::Vector3d& v) const noexcept {
    return diagonal_ ? Eigen::Vector3d(d_.cwiseProduct(v)) : Eigen::Vector3d(J_ * v);
  }
  Eigen::Vector3d inverse_times(const Eigen::Vector3d& v) const noexcept {
    return diagonal_ ? Eigen::Vector3d(d_inv_.cwiseProduct(v)) : Eigen::Vector3d(J_inv_ * v);
  }
  const Eigen::Matrix3d& matrix() const noexcept { return J_; }

 private:
  Eigen::Matrix3d J_ = Eigen::Matrix3d::Identity(), J_inv_ = Eigen::Matrix3d::Identity();
  bool diagonal_ = true;
  Eigen::Vector3d d_ = Eigen::Vector3d::Ones(), d_inv_ = Eigen::Vector3d::Ones();
};

}  // namespace geoflight::model
