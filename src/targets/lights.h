// SPDX-License-Identifier: MIT
// Extracted lights in each engine's own light form (pure math on the light records; the
// formulas per engine, with the engine code they were read from, are in formats/targets.md,
// section "Lights").
//
// A light record holds, in the engine frame, the unit direction d towards the light and its
// irradiance at normal incidence E_sun (per channel, in the map's units). Every target's SH
// make the engine shade a Lambertian surface of albedo a with radiance a E_sky(n) / pi. The
// engine shades a directional light of linear colour c and intensity I as
// a f c I max(0, n . d), where f is its Lambert factor: 1/pi where the diffuse BRDF carries
// it (three.js, Babylon.js, glTF viewers, Filament, Unreal), 1 where it does not (Unity
// built-in and URP, Godot with non-physical light units, which multiplies the energy by pi
// and divides by pi again). The light matches the SH when f c I = E_sun / pi, that is
// c I = E_sun / (pi f) = light_scale(t) E_sun; sky and light then sum to a E(n) / pi of the
// whole map, up to the residual SH's error.
#pragma once

#include <array>

#include "core/vec3.h"
#include "targets/targets.h"

namespace shbake::targets {

struct EngineLight {
  Vec3 to_light;                  ///< unit, engine frame: the direction the light comes from
  std::array<double, 3> color{};  ///< linear RGB, largest component 1 (0, 0, 0 if E_sun <= 0)
  double intensity = 0;           ///< engine units: color * intensity = light_scale * E_sun
  double angular_radius = 0;      ///< radians, of the cap the light covered
};

/// The factor from E_sun to the engine's colour times intensity: 1/pi for unity and godot
/// (their light term has no 1/pi), `data_scale` for directx (its lights are in the scale of
/// its SH, E or E/pi), 1 for the rest.
double light_scale(Target t, double data_scale) noexcept;

/// `light` (direction in the engine frame) as the engine's directional light.
EngineLight engine_light(Target t, double data_scale, const envmap::LightRecord& light);

/// The inverse of engine_light: the record of a light the engine form describes, direction
/// normalize(to_light), irradiance color * intensity / light_scale(t, data_scale), the
/// angular radius and the solid angle 4 pi sin^2(r / 2) of that cap (what engine_light's
/// record gave r from). The engine forms hold no mean radiance or texel count: those stay 0.
envmap::LightRecord light_from_engine(Target t, double data_scale, const EngineLight& light);

/// IEC 61966-2-1 sRGB encoding of a linear value in [0, 1] (for engines whose light colour
/// is entered sRGB-encoded: three.js ObjectLoader colour strings, Godot, Unity's inspector),
/// and its inverse on [0, 1] (values outside are clamped).
double srgb_encode(double linear) noexcept;
double srgb_decode(double encoded) noexcept;

/// Unit quaternion (x, y, z, w) of the shortest rotation taking +Z to unit d: a glTF node
/// with this rotation has its -Z axis (a KHR_lights_punctual light's direction) along -d.
std::array<double, 4> rotation_from_z(Vec3 d) noexcept;
/// +Z turned by the unit quaternion q (x, y, z, w): the inverse of rotation_from_z.
Vec3 z_turned_by(const std::array<double, 4>& q) noexcept;

/// Euler angles in degrees of a light whose forward axis points along -to_light:
/// Unity (transform.eulerAngles, Z-X-Y order, forward +Z): (x, y, 0);
/// Unreal (FRotator, forward +X): (pitch, yaw, roll 0);
/// Godot (rotation_degrees, Y-X-Z order, forward -Z): (x, y, 0).
std::array<double, 3> unity_euler_degrees(Vec3 to_light) noexcept;
std::array<double, 3> unreal_rotator_degrees(Vec3 to_light) noexcept;
std::array<double, 3> godot_euler_degrees(Vec3 to_light) noexcept;
/// The inverses: the unit direction to the light of a light with these angles (the third
/// angle, roll about the forward axis, does not move it).
Vec3 to_light_from_unity_euler(const std::array<double, 3>& degrees) noexcept;
Vec3 to_light_from_unreal_rotator(const std::array<double, 3>& degrees) noexcept;
Vec3 to_light_from_godot_euler(const std::array<double, 3>& degrees) noexcept;

}  // namespace shbake::targets
