// SPDX-License-Identifier: MIT
#include "bake/preview_glossy.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/cancel.h"

namespace shbake::bake {

GlossySpheres render_glossy_spheres(const GlossyScene& scene, int s, const Exec& exec) {
  GlossySpheres out;
  const std::string sub = " (left seen from +Z, right from -Z, each by its own camera)";
  out.shaded = new_preview_image("spheres_glossy", "spheres", "radiance",
                                 "the material lit by the SH lighting through the glossy shader path: sum (R L)_lm "
                                 "B_lm(w_o) with the texture's stored texels" + sub, 2 * s, s, true);
  out.reference = new_preview_image("spheres_glossy_reference", "spheres", "radiance",
                                    "the material lit by the map's cells, brute force: sum L f max(0, cos) dOmega" + sub,
                                    2 * s, s, true);
  out.error = new_preview_image("spheres_glossy_error", "spheres", "relative error",
                                "|G - G_ref| / max(G_ref, floor * peak), per channel", 2 * s, s, true);
  const auto rows = static_cast<std::size_t>(s);
  std::vector<std::array<double, 3>> row_peak(rows);
  // Pass 1: both values per pixel; |G - G_ref| waits in the error image for the peak.
  parallel_for(exec, rows, [&](std::size_t jr) {
    const int j = static_cast<int>(jr);
    brdf::GlossyShader shader(*scene.lighting, scene.texture);
    // A pixel is a brute-force sum over every cell: check at nearly every pixel.
    CancelPoll poll(exec.cancel, 8 * scene.samples.dirs.size());
    std::array<double, 3> peak{};
    for (int i = 0; i < 2 * s; ++i) {
      Vec3 n;
      bool back = false;
      if (!sphere_normal(i, j, s, n, back)) continue;
      poll.step();
      const Vec3 nf = scene.frame * n;
      const Vec3 vf = scene.frame * Vec3{0.0, 0.0, back ? -1.0 : 1.0};
      const std::vector<double> g = shader.shade(nf, vf);
      const std::array<double, 3> r = brdf::brute_force_glossy(*scene.material, scene.samples, nf, vf);
      const std::size_t p = 4 * (jr * static_cast<std::size_t>(2 * s) + static_cast<std::size_t>(i));
      for (std::size_t c = 0; c < 3; ++c) {
        out.shaded.exact[p + c] = static_cast<float>(g[c]);
        out.reference.exact[p + c] = static_cast<float>(r[c]);
        out.error.exact[p + c] = static_cast<float>(std::fabs(g[c] - r[c]));
        peak[c] = std::max(peak[c], r[c]);
      }
      out.shaded.exact[p + 3] = out.reference.exact[p + 3] = out.error.exact[p + 3] = 1.0f;
    }
    row_peak[jr] = peak;
  });
  std::array<double, 3> peak{};
  for (const auto& rp : row_peak) {
    for (std::size_t c = 0; c < 3; ++c) peak[c] = std::max(peak[c], rp[c]);
  }
  // Pass 2: divide, with G_ref read back from its float image (a relative change of 6e-8).
  std::vector<double> row_sum(rows, 0.0), row_max(rows, 0.0);
  std::vector<std::size_t> row_pixels(rows, 0);
  parallel_for(exec, rows, [&](std::size_t jr) {
    for (std::size_t q = jr * static_cast<std::size_t>(2 * s); q < (jr + 1) * static_cast<std::size_t>(2 * s); ++q) {
      float* e = &out.error.exact[4 * q];
      if (e[3] == 0.0f) continue;
      double worst = 0.0;
      for (std::size_t c = 0; c < 3; ++c) {
        const double denom = std::max(static_cast<double>(out.reference.exact[4 * q + c]), scene.relative_floor * peak[c]);
        const double rel = denom > 0.0 ? e[c] / denom : e[c];
        e[c] = static_cast<float>(rel);
        worst = std::max(worst, rel);
      }
      row_sum[jr] += worst;
      row_max[jr] = std::max(row_max[jr], worst);
      ++row_pixels[jr];
    }
  });
  double sum = 0.0;
  std::size_t pixels = 0;
  for (std::size_t j = 0; j < rows; ++j) {
    sum += row_sum[j];
    pixels += row_pixels[j];
    out.max_relative_error = std::max(out.max_relative_error, row_max[j]);
  }
  out.mean_relative_error = pixels > 0 ? sum / static_cast<double>(pixels) : 0.0;
  return out;
}

}  // namespace shbake::bake
