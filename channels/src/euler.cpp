// Euler angles and quaternions (animcurve/channels/euler.hpp).
#define GLM_ENABLE_EXPERIMENTAL
#include <animcurve/channels/euler.hpp>

#include <cstddef>
#include <iterator>

#include <glm/gtx/euler_angles.hpp>
#include <glm/mat4x4.hpp>

namespace animcurve {

std::optional<RotationOrder> parse_rotation_order(std::string_view name) {
  for (std::size_t i = 0; i < std::size(kRotationOrderNames); ++i) {
    if (kRotationOrderNames[i] == name) return static_cast<RotationOrder>(i);
  }
  return std::nullopt;
}

std::string_view to_string(RotationOrder order) {
  return kRotationOrderNames[static_cast<std::size_t>(order)];
}

std::array<int, 3> rotation_axes(RotationOrder order) {
  const std::string_view name = to_string(order);
  return {name[0] - 'x', name[1] - 'x', name[2] - 'x'};
}

glm::dquat euler_to_quat(const glm::dvec3& radians, RotationOrder order) {
  glm::dquat q(1.0, 0.0, 0.0, 0.0);
  for (int axis : rotation_axes(order)) {
    glm::dvec3 a(0.0);
    a[axis] = 1.0;
    q = glm::angleAxis(radians[axis], a) * q;
  }
  return q;
}

glm::dvec3 quat_to_euler(const glm::dquat& q, RotationOrder order) {
  // Applying a, then b, then c is the matrix Rc · Rb · Ra, which glm's extractEulerAngleCBA
  // takes apart into its angles (c, b, a).
  const glm::dmat4 m = glm::mat4_cast(q);
  double x = 0, y = 0, z = 0;
  switch (order) {
    case RotationOrder::xyz: glm::extractEulerAngleZYX(m, z, y, x); break;
    case RotationOrder::xzy: glm::extractEulerAngleYZX(m, y, z, x); break;
    case RotationOrder::yxz: glm::extractEulerAngleZXY(m, z, x, y); break;
    case RotationOrder::yzx: glm::extractEulerAngleXZY(m, x, z, y); break;
    case RotationOrder::zxy: glm::extractEulerAngleYXZ(m, y, x, z); break;
    case RotationOrder::zyx: glm::extractEulerAngleXYZ(m, x, y, z); break;
  }
  return {x, y, z};
}

}  // namespace animcurve
