#include <gtest/gtest.h>

#include <random>

#include "geoflight/math/so3.hpp"
#include "geoflight/math/unit_vector.hpp"

using namespace geoflight::math;

namespace {
Eigen::Vector3d random_vector(std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return {u(rng), u(rng), u(rng)};
}
}  // namespace

TEST(SO3, HatIsCrossProductAndVeeInvertsIt) {
  std::mt19937_64 rng(1);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d a = random_vector(rng, 3), b = random_vector(rng, 3);
    EXPECT_LT((hat(a) * b - a.cross(b)).norm(), 1e-14);
    EXPECT_LT((vee(hat(a)) - a).norm(), 1e-15);
    EXPECT_LT((hat(a) + hat(a).transpose()).norm(), 0.0 + 1e-300);
  }
}

TEST(SO3, ExpIsARotationAndLogInvertsIt) {
  std::mt19937_64 rng(2);
  for (int i = 0; i < 1000; ++i) {
    Eigen::Vector3d phi = random_vector(rng, 1.0);
    phi *= (i % 10 == 0 ? 1e-7 : (kPi - 1e-9) * std::uniform_real_distribution<double>(0, 1)(rng)) / phi.norm();
    const Eigen::Matrix3d R = exp_so3(phi);
    EXPECT_LT(orthogonality_error(R), 1e-14);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
    EXPECT_LT((log_so3(R) - phi).norm(), 1e-9 * std::max(1.0, 1.0 / (kPi - phi.norm()))) << phi.transpose();
  }
}

TEST(SO3, ExpMatchesEigenAngleAxis) {
  std::mt19937_64 rng(3);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d phi = random_vector(rng, 2.0);
    const Eigen::Matrix3d ref = Eigen::AngleAxisd(phi.norm(), phi.normalized()).toRotationMatrix();
    EXPECT_LT((exp_so3(phi) - ref).norm(), 1e-14);
  }
}

TEST(SO3, LogNearPiRecoversTheAxis) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1, -2, 0.5).normalized();
  for (double t : {kPi, kPi - 1e-6, kPi - 1e-3}) {
    const Eigen::Vector3d phi = log_so3(Eigen::AngleAxisd(t, axis).toRotationMatrix());
    EXPECT_NEAR(phi.norm(), t, 1e-7);
    EXPECT_GT(std::abs(phi.normalized().dot(axis)), 1.0 - 1e-10);
  }
}

TEST(SO3, ProjectionReturnsTheNearestRotation) {
  std::mt19937_64 rng(4);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Matrix3d R = exp_so3(random_vector(rng, 3.0));
    Eigen::Matrix3d noisy = R;
    for (int k = 0; k < 9; ++k) noisy.data()[k] += 1e-4 * std::normal_distribution<double>()(rng);
    const Eigen::Matrix3d P = project_to_so3(noisy, 3);
    EXPECT_LT(orthogonality_error(P), 1e-14);
    // The polar factor from the SVD is the exact Frobenius-nearest rotation.
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(noisy, Eigen::ComputeFullU | Eigen::ComputeFullV);
    EXPECT_LT((P - svd.matrixU() * svd.matrixV().transpose()).norm(), 1e-12);
  }
}

TEST(SO3, EulerMatchesEquation3) {
  const double phi = 0.3, theta = -0.4, psi = 1.1;
  const double cf = std::cos(phi), sf = std::sin(phi), ct = std::cos(theta), st = std::sin(theta),
               cp = std::cos(psi), sp = std::sin(psi);
  Eigen::Matrix3d eq3;
  eq3 << ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp,  //
      ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp,     //
      -st, sf * ct, cf * ct;
  EXPECT_LT((rotation_from_euler(phi, theta, psi) - eq3).norm(), 1e-15);
  EXPECT_NEAR(yaw_of(eq3), psi, 1e-15);
}

TEST(UnitVector, DerivativesMatchFiniteDifferences) {
  // x(t) = a + b t + c t^2 + d t^3 around t = 0.
  const Eigen::Vector3d a(1, -2, 3), b(0.5, 0.7, -0.2), c(-0.3, 0.1, 0.4), d(0.2, -0.1, 0.3);
  auto x = [&](double t) { return Eigen::Vector3d(a + b * t + c * t * t + d * t * t * t); };
  const auto u = normalize_with_derivatives(a, b, 2.0 * c);
  const double h = 1e-4;
  const Eigen::Vector3d fd1 = (x(h).normalized() - x(-h).normalized()) / (2 * h);
  const Eigen::Vector3d fd2 = (x(h).normalized() - 2 * x(0).normalized() + x(-h).normalized()) / (h * h);
  EXPECT_LT((u.u - a.normalized()).norm(), 1e-15);
  EXPECT_LT((u.du - fd1).norm(), 1e-8);
  EXPECT_LT((u.ddu - fd2).norm(), 1e-6);
}
