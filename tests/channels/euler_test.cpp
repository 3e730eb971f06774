// Euler angles of a quaternion in every rotation order: euler_to_quat (whose matrix product
// tests/io/gltf_export_test.cpp checks) of quat_to_euler's angles is the same rotation, and
// angles inside the principal ranges come back as they were.
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include <animcurve/channels/euler.hpp>

namespace animcurve {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Euler, AnglesOfAQuaternionComposeBackToIt) {
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k < 500; ++k) {
    glm::dquat q(n(rng), n(rng), n(rng), n(rng));
    q = glm::normalize(q);
    for (std::size_t o = 0; o < std::size(kRotationOrderNames); ++o) {
      const auto order = static_cast<RotationOrder>(o);
      const glm::dvec3 a = quat_to_euler(q, order);
      const glm::dquat back = euler_to_quat(a, order);
      EXPECT_NEAR(std::abs(glm::dot(back, q)), 1.0, 1e-12) << kRotationOrderNames[o] << " " << k;
      const int middle = rotation_axes(order)[1];
      EXPECT_LE(std::abs(a[middle]), kPi / 2 + 1e-12);
      for (int axis = 0; axis < 3; ++axis) EXPECT_LE(std::abs(a[axis]), kPi + 1e-12);
    }
  }
}

TEST(Euler, PrincipalAnglesComeBack) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> wide(-kPi + 1e-3, kPi - 1e-3);
  std::uniform_real_distribution<double> narrow(-kPi / 2 + 1e-3, kPi / 2 - 1e-3);
  for (int k = 0; k < 300; ++k) {
    for (std::size_t o = 0; o < std::size(kRotationOrderNames); ++o) {
      const auto order = static_cast<RotationOrder>(o);
      const std::array<int, 3> axes = rotation_axes(order);
      glm::dvec3 a;
      a[axes[0]] = wide(rng);
      a[axes[1]] = narrow(rng);
      a[axes[2]] = wide(rng);
      const glm::dvec3 got = quat_to_euler(euler_to_quat(a, order), order);
      for (int axis = 0; axis < 3; ++axis) {
        EXPECT_NEAR(got[axis], a[axis], 1e-9) << kRotationOrderNames[o] << " axis " << axis;
      }
    }
  }
}

}  // namespace
}  // namespace animcurve
