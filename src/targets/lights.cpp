// SPDX-License-Identifier: MIT
#include "targets/lights.h"

#include <algorithm>
#include <cmath>

#include "core/constants.h"

namespace shbake::targets {
namespace {

constexpr double kDegrees = 180.0 / kPi;

double degrees_atan2(double y, double x) noexcept { return std::atan2(y, x) * kDegrees; }

struct CosSin {
  double c, s;
};
CosSin cos_sin_degrees(double degrees) noexcept {
  const double r = degrees / kDegrees;
  return {std::cos(r), std::sin(r)};
}

}  // namespace

double light_scale(Target t, double data_scale) noexcept {
  switch (t) {
    case Target::unity:
    case Target::godot: return 1.0 / kPi;
    case Target::native:
    case Target::directx: return data_scale;
    case Target::three:
    case Target::unreal:
    case Target::babylon:
    case Target::gltf:
    case Target::filament: return 1.0;
  }
  return 1.0;
}

EngineLight engine_light(Target t, double data_scale, const envmap::LightRecord& light) {
  EngineLight out;
  out.to_light = normalize(light.direction);
  out.angular_radius = light.angular_radius;
  const double s = light_scale(t, data_scale);
  const double peak = std::max({light.irradiance[0], light.irradiance[1], light.irradiance[2]});
  if (peak > 0.0) {
    for (std::size_t c = 0; c < 3; ++c) out.color[c] = std::max(0.0, light.irradiance[c] / peak);
    out.intensity = s * peak;
  }
  return out;
}

envmap::LightRecord light_from_engine(Target t, double data_scale, const EngineLight& light) {
  envmap::LightRecord out;
  out.direction = normalize(light.to_light);
  const double s = light_scale(t, data_scale);
  for (std::size_t c = 0; c < 3; ++c) out.irradiance[c] = light.color[c] * light.intensity / s;
  out.angular_radius = light.angular_radius;
  const double half = std::sin(0.5 * light.angular_radius);
  out.solid_angle = kFourPi * half * half;
  return out;
}

double srgb_encode(double linear) noexcept {
  const double v = std::clamp(linear, 0.0, 1.0);
  if (v == 1.0) return 1.0;
  return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
}

double srgb_decode(double encoded) noexcept {
  const double v = std::clamp(encoded, 0.0, 1.0);
  if (v == 1.0) return 1.0;
  return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}

std::array<double, 4> rotation_from_z(Vec3 d) noexcept {
  // q = (cross(z, d), 1 + z . d) normalised; opposite vectors turn half a turn about +X.
  const double w = 1.0 + d.z;
  if (w < 1e-12) return {1.0, 0.0, 0.0, 0.0};
  const double x = -d.y, y = d.x;
  const double n = std::sqrt(x * x + y * y + w * w);
  return {x / n, y / n, 0.0, w / n};
}

Vec3 z_turned_by(const std::array<double, 4>& q) noexcept {
  // Third column of the rotation matrix of (x, y, z, w).
  const double x = q[0], y = q[1], z = q[2], w = q[3];
  return {2.0 * (x * z + w * y), 2.0 * (y * z - w * x), 1.0 - 2.0 * (x * x + y * y)};
}

std::array<double, 3> unity_euler_degrees(Vec3 to_light) noexcept {
  // forward f = -to_light = (sin y cos x, -sin x, cos y cos x) for Unity's Z-X-Y rotation.
  const Vec3 f = -1.0 * to_light;
  return {degrees_atan2(-f.y, std::hypot(f.x, f.z)), degrees_atan2(f.x, f.z), 0.0};
}

std::array<double, 3> unreal_rotator_degrees(Vec3 to_light) noexcept {
  // FVector::Rotation of the forward axis f = -to_light: pitch from the XY plane, yaw about +Z.
  const Vec3 f = -1.0 * to_light;
  return {degrees_atan2(f.z, std::hypot(f.x, f.y)), degrees_atan2(f.y, f.x), 0.0};
}

std::array<double, 3> godot_euler_degrees(Vec3 to_light) noexcept {
  // forward f = -basis.z = -to_light = (-sin y cos x, sin x, -cos y cos x) for Y-X-Z order.
  const Vec3 f = -1.0 * to_light;
  return {degrees_atan2(f.y, std::hypot(f.x, f.z)), degrees_atan2(-f.x, -f.z), 0.0};
}

Vec3 to_light_from_unity_euler(const std::array<double, 3>& degrees) noexcept {
  const CosSin x = cos_sin_degrees(degrees[0]), y = cos_sin_degrees(degrees[1]);
  return -1.0 * Vec3{y.s * x.c, -x.s, y.c * x.c};
}

Vec3 to_light_from_unreal_rotator(const std::array<double, 3>& degrees) noexcept {
  const CosSin pitch = cos_sin_degrees(degrees[0]), yaw = cos_sin_degrees(degrees[1]);
  return -1.0 * Vec3{pitch.c * yaw.c, pitch.c * yaw.s, pitch.s};
}

Vec3 to_light_from_godot_euler(const std::array<double, 3>& degrees) noexcept {
  const CosSin x = cos_sin_degrees(degrees[0]), y = cos_sin_degrees(degrees[1]);
  return -1.0 * Vec3{-y.s * x.c, x.s, -y.c * x.c};
}

}  // namespace shbake::targets
