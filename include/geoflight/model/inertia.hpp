#pragma once
// The inertia tensor J (body, kg m^2) as the per-step code uses it: J v and J^-1 v. Most
// vehicles have a diagonal J (the ArDrone's is); for those both products are three
// multiplications instead of a full 3x3 product. Chosen once, at construction.

#include <Eigen/Core>
#include <Eigen/LU>

namespace geoflight::model {

/// In the scalar S of the code that uses it; built from the double tensor of QuadrotorParams
/// (inverted in double, then rounded to S).
template <class S>
class InertiaT {
 public:
  using Vector3 = Eigen::Matrix<S, 3, 1>;
  using Matrix3 = Eigen::Matrix<S, 3, 3>;

  InertiaT() = default;
  /// `J` must be invertible (QuadrotorParams::check tests that it is symmetric positive definite).
  explicit InertiaT(const Eigen::Matrix3d& J)
      : J_(J.cast<S>()),
        J_inv_(J.inverse().cast<S>()),
        diagonal_(J.isDiagonal(0.0)),
        d_(J_.diagonal()),
        d_inv_(J_inv_.diagonal()) {}

  Vector3 times(const Vector3& v) const noexcept { return diagonal_ ? Vector3(d_.cwiseProduct(v)) : Vector3(J_ * v); }
  Vector3 inverse_times(const Vector3& v) const noexcept {
    return diagonal_ ? Vector3(d_inv_.cwiseProduct(v)) : Vector3(J_inv_ * v);
  }
  const Matrix3& matrix() const noexcept { return J_; }

 private:
  Matrix3 J_ = Matrix3::Identity(), J_inv_ = Matrix3::Identity();
  bool diagonal_ = true;
  Vector3 d_ = Vector3::Ones(), d_inv_ = Vector3::Ones();
};

using Inertia = InertiaT<double>;

}  // namespace geoflight::model
