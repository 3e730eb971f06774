// Euler angles and quaternions: the rotation orders that `animcurve export` composes Euler
// channels in (io/gltf.hpp) and that `animcurve view` shows quaternion tracks in.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

namespace animcurve {

// The order Euler angles are applied in: xyz applies X first, then Y, then Z, so the rotation
// is q = qz · qy · qx (Maya's default).
enum class RotationOrder : std::uint8_t { xyz, xzy, yxz, yzx, zxy, zyx };
inline constexpr std::string_view kRotationOrderNames[] = {"xyz", "xzy", "yxz",
                                                           "yzx", "zxy", "zyx"};
std::optional<RotationOrder> parse_rotation_order(std::string_view name);
std::string_view to_string(RotationOrder order);
// The axes of an order in the order they are applied (0 = x, 1 = y, 2 = z).
std::array<int, 3> rotation_axes(RotationOrder order);

// The rotation of Euler angles (radians about x, y and z) applied in `order`.
glm::dquat euler_to_quat(const glm::dvec3& radians, RotationOrder order);
// The Euler angles (radians about x, y and z) of a unit quaternion in `order`: euler_to_quat of
// them is ±q. The first and last angles applied lie in (−π, π], the middle one in [−π/2, π/2];
// at the middle angle's ±π/2 (gimbal lock) the first angle applied takes the whole turn about
// the shared axis.
glm::dvec3 quat_to_euler(const glm::dquat& q, RotationOrder order);

}  // namespace animcurve
