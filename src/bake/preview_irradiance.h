// SPDX-License-Identifier: MIT
// The irradiance images of `shbake preview` (bake/preview.h): the lat-long images of the
// map, its SH reconstruction, E, E_ref and their relative error, and the same comparison
// at the normals of the spheres view. Internal to src/bake (preview.cpp and
// preview_irradiance.cpp).
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

#include "bake/verify.h"
#include "core/mat3.h"
#include "core/parallel.h"
#include "envmap/irradiance_reference.h"
#include "envmap/latlong.h"
#include "io/preview_files.h"

namespace shbake::bake {

// Solid-angle weighted box sums of texels over a lat-long grid and its coarser levels
// (level k + 1 has ceil(w/2) x ceil(h/2) texels; texel (x, y) is the parent of 2x, 2x+1 and
// 2y, 2y+1 below it).
class LatLongPyramid {
 public:
  LatLongPyramid(int w, int h) {
    for (;;) {
      levels_.push_back({w, h, std::vector<double>(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4)});
      if (w == 1 && h == 1) break;
      w = (w + 1) / 2;
      h = (h + 1) / 2;
    }
  }
  int index_of(Vec3 d) const noexcept {
    const Level& l = levels_.front();
    const envmap::LatLongUv uv = envmap::dir_to_latlong(d);
    const int x = std::clamp(static_cast<int>(uv.u * l.w), 0, l.w - 1);
    const int y = std::clamp(static_cast<int>(uv.v * l.h), 0, l.h - 1);
    return y * l.w + x;
  }
  void add(int index, double omega, const float* rgb) noexcept {
    double* s = &levels_.front().sums[static_cast<std::size_t>(index) * 4];
    for (int c = 0; c < 3; ++c) s[c] += static_cast<double>(rgb[c]) * omega;
    s[3] += omega;
  }
  void build() {
    for (std::size_t k = 0; k + 1 < levels_.size(); ++k) {
      const Level& child = levels_[k];
      Level& parent = levels_[k + 1];
      for (int y = 0; y < child.h; ++y) {
        for (int x = 0; x < child.w; ++x) {
          const double* s = &child.sums[(static_cast<std::size_t>(y) * static_cast<std::size_t>(child.w) +
                                         static_cast<std::size_t>(x)) * 4];
          double* p = &parent.sums[(static_cast<std::size_t>(y / 2) * static_cast<std::size_t>(parent.w) +
                                    static_cast<std::size_t>(x / 2)) * 4];
          for (int c = 0; c < 4; ++c) p[c] += s[c];
        }
      }
    }
  }
  /// Average radiance of texel (x, y), from the finest level that holds a map texel.
  std::array<double, 3> value(int x, int y) const noexcept {
    for (const Level& l : levels_) {
      const double* s = &l.sums[(static_cast<std::size_t>(y) * static_cast<std::size_t>(l.w) +
                                 static_cast<std::size_t>(x)) * 4];
      if (s[3] > 0.0) return {s[0] / s[3], s[1] / s[3], s[2] / s[3]};
      x /= 2;
      y /= 2;
    }
    return {};
  }

 private:
  struct Level {
    int w, h;
    std::vector<double> sums;  // R, G, B (sum L dOmega), sum dOmega
  };
  std::vector<Level> levels_;
};

// What every image of the irradiance comparison is computed from.
struct IrradianceComparison {
  const FileFunction& fn;
  Mat3 frame;                                  // base frame -> file frame
  const envmap::IrradianceReference& reference;
  const Exec& exec;
};

struct LatLongPreview {
  io::PreviewImage map, reconstruction, irradiance, reference, error;
  std::array<double, 3> peak{};  // of E_ref over the texels
  double bound = 0.0;            // the largest bound of the reference / denominator
};

// The lat-long images, a row at a time. The error needs the peak of E_ref over every
// texel, so the first pass keeps |E - E_ref| in the error image and the reference's bound
// aside, as floats (the error image is float anyway; the bound is an estimate), and the
// second pass divides, with E_ref read back from its float image (a relative change of 6e-8).
LatLongPreview render_latlong_images(const IrradianceComparison& cmp, const LatLongPyramid& pyramid, int w, int lmax);

struct SpherePreview {
  io::PreviewImage irradiance, reference, error;
  double bound = 0.0;
};

// The spheres images: normals of the two views; the lat-long peak is known, so one pass.
SpherePreview render_sphere_images(const IrradianceComparison& cmp, int s, const std::array<double, 3>& peak);

}  // namespace shbake::bake
