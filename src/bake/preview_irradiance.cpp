// SPDX-License-Identifier: MIT
#include "bake/preview_irradiance.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "bake/preview.h"
#include "bake/preview_glossy.h"
#include "core/cancel.h"
#include "core/constants.h"

namespace shbake::bake {
namespace {

// |E - E_ref| / max(E_ref, kRelativeFloor * peak) per channel into dst; returns the
// largest bound / denominator.
double relative_error(const std::array<double, 3>& diff, const std::array<double, 3>& ref,
                      const std::array<double, 3>& ref_bound, const std::array<double, 3>& peak, float* dst) {
  double b = 0.0;
  for (std::size_t c = 0; c < 3; ++c) {
    const double denom = std::max(ref[c], kRelativeFloor * peak[c]);
    dst[c] = static_cast<float>(denom > 0.0 ? diff[c] / denom : diff[c]);
    if (denom > 0.0) b = std::max(b, ref_bound[c] / denom);
  }
  return b;
}

}  // namespace

LatLongPreview render_latlong_images(const IrradianceComparison& cmp, const LatLongPyramid& pyramid, int w, int lmax) {
  const int h = w / 2;
  const std::string size = std::to_string(w) + "x" + std::to_string(h);
  LatLongPreview out{
      new_preview_image("latlong_map", "latlong", "radiance",
                        "the map's radiance, solid-angle weighted box average into " + size, w, h, false),
      new_preview_image("latlong_reconstruction", "latlong", "radiance",
                        "SH radiance reconstruction f(d), lmax " + std::to_string(lmax), w, h, false),
      new_preview_image("latlong_irradiance", "latlong", "irradiance / pi",
                        "SH irradiance E(n) / pi (white Lambertian radiance)", w, h, false),
      new_preview_image("latlong_irradiance_reference", "latlong", "irradiance / pi",
                        "brute-force irradiance E_ref(n) / pi of the map's texels", w, h, false),
      new_preview_image("latlong_irradiance_error", "latlong", "relative error",
                        "|E - E_ref| / max(E_ref, floor * peak), per channel", w, h, false)};
  const std::size_t texels = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  std::vector<float> ll_bound(3 * texels);
  std::vector<std::array<double, 3>> row_peak(static_cast<std::size_t>(h));
  parallel_for(cmp.exec, static_cast<std::size_t>(h), [&](std::size_t yr) {
    const int y = static_cast<int>(yr);
    std::vector<double> scratch(static_cast<std::size_t>(cmp.fn.scratch_size()));
    // Two evaluations of 4 n multiply-adds and a brute-force estimate per texel: a row of
    // a wide preview at a high lmax is seconds of work.
    CancelPoll poll(cmp.exec.cancel, 8 * scratch.size());
    std::array<double, 3> peak{};
    for (int x = 0; x < w; ++x) {
      poll.step();
      const std::size_t p = yr * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
      const Vec3 base = envmap::latlong_to_dir((x + 0.5) / w, (y + 0.5) / h);
      const Vec3 d = cmp.frame * base;
      const auto m = pyramid.value(x, y);
      const auto f = cmp.fn.stored(d, scratch);
      const auto e = cmp.fn.irradiance(d, scratch);
      const envmap::IrradianceEstimate r = cmp.reference.evaluate(base);
      for (std::size_t c = 0; c < 3; ++c) {
        out.map.exact[3 * p + c] = static_cast<float>(m[c]);
        out.reconstruction.exact[3 * p + c] = static_cast<float>(f[c]);
        out.irradiance.exact[3 * p + c] = static_cast<float>(e[c] / kPi);
        out.reference.exact[3 * p + c] = static_cast<float>(r.value[c] / kPi);
        out.error.exact[3 * p + c] = static_cast<float>(std::fabs(e[c] - r.value[c]));
        ll_bound[3 * p + c] = static_cast<float>(r.bound[c]);
        peak[c] = std::max(peak[c], r.value[c]);
      }
    }
    row_peak[yr] = peak;
  });
  for (const auto& rp : row_peak) {
    for (std::size_t c = 0; c < 3; ++c) out.peak[c] = std::max(out.peak[c], rp[c]);
  }
  std::vector<double> row_bound(static_cast<std::size_t>(h), 0.0);
  parallel_for(cmp.exec, static_cast<std::size_t>(h), [&](std::size_t yr) {
    for (std::size_t p = yr * static_cast<std::size_t>(w); p < (yr + 1) * static_cast<std::size_t>(w); ++p) {
      std::array<double, 3> diff{}, ref{}, ref_bound{};
      for (std::size_t c = 0; c < 3; ++c) {
        diff[c] = out.error.exact[3 * p + c];
        ref[c] = kPi * static_cast<double>(out.reference.exact[3 * p + c]);
        ref_bound[c] = ll_bound[3 * p + c];
      }
      row_bound[yr] = std::max(row_bound[yr], relative_error(diff, ref, ref_bound, out.peak, &out.error.exact[3 * p]));
    }
  });
  out.bound = *std::max_element(row_bound.begin(), row_bound.end());
  return out;
}

SpherePreview render_sphere_images(const IrradianceComparison& cmp, int s, const std::array<double, 3>& peak) {
  SpherePreview out{
      new_preview_image("spheres_irradiance", "spheres", "irradiance / pi",
                        "white Lambertian sphere lit by the SH irradiance, E(n) / pi", 2 * s, s, true),
      new_preview_image("spheres_irradiance_reference", "spheres", "irradiance / pi",
                        "white Lambertian sphere lit by the map (brute force), E_ref(n) / pi", 2 * s, s, true),
      new_preview_image("spheres_irradiance_error", "spheres", "relative error",
                        "|E - E_ref| / max(E_ref, floor * peak) at the spheres' normals", 2 * s, s, true)};
  std::vector<double> row_bound(static_cast<std::size_t>(s), 0.0);
  parallel_for(cmp.exec, static_cast<std::size_t>(s), [&](std::size_t jr) {
    const int j = static_cast<int>(jr);
    std::vector<double> scratch(static_cast<std::size_t>(cmp.fn.scratch_size()));
    CancelPoll poll(cmp.exec.cancel, 4 * scratch.size());
    for (int i = 0; i < 2 * s; ++i) {
      poll.step();
      Vec3 n;
      bool back = false;
      if (!sphere_normal(i, j, s, n, back)) continue;
      const std::size_t p = jr * static_cast<std::size_t>(2 * s) + static_cast<std::size_t>(i);
      const Vec3 d = cmp.frame * n;
      const auto e = cmp.fn.irradiance(d, scratch);
      const envmap::IrradianceEstimate r = cmp.reference.evaluate(n);
      std::array<double, 3> diff{};
      for (std::size_t c = 0; c < 3; ++c) {
        out.irradiance.exact[4 * p + c] = static_cast<float>(e[c] / kPi);
        out.reference.exact[4 * p + c] = static_cast<float>(r.value[c] / kPi);
        diff[c] = std::fabs(e[c] - r.value[c]);
      }
      row_bound[jr] = std::max(row_bound[jr], relative_error(diff, r.value, r.bound, peak, &out.error.exact[4 * p]));
      out.irradiance.exact[4 * p + 3] = out.reference.exact[4 * p + 3] = out.error.exact[4 * p + 3] = 1.0f;
    }
  });
  out.bound = *std::max_element(row_bound.begin(), row_bound.end());
  return out;
}

}  // namespace shbake::bake
