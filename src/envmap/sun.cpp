// SPDX-License-Identifier: MIT
#include "envmap/sun.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/constants.h"
#include "core/error.h"

namespace shbake::envmap {
namespace {

constexpr int kBinsPerOctave = 64;
constexpr int kMinExponent = -160;  // frexp exponents of positive doubles from float data
constexpr int kMaxExponent = 160;
constexpr int kBins = (kMaxExponent - kMinExponent) * kBinsPerOctave;

int bin_of(double y) {
  int e = 0;
  const double m = std::frexp(y, &e);  // y = m 2^e, m in [0.5, 1)
  const int sub = static_cast<int>((m - 0.5) * 2.0 * kBinsPerOctave);
  return std::clamp((e - kMinExponent) * kBinsPerOctave + sub, 0, kBins - 1);
}

double bin_centre(int bin) {
  const int e = bin / kBinsPerOctave + kMinExponent;
  const double m = 0.5 + (bin % kBinsPerOctave + 0.5) / (2.0 * kBinsPerOctave);
  return std::ldexp(m, e);
}

double luminance(const std::array<double, 3>& w, const float* px) {
  return w[0] * px[0] + w[1] * px[1] + w[2] * px[2];
}

}  // namespace

LuminanceStats::LuminanceStats(const std::array<double, 3>& weights)
    : weights_(weights), bins_(kBins, 0.0) {}

void LuminanceStats::add_rows(const Layout& layout, int y0, int rows, std::span<const float> rgb) {
  const auto w = static_cast<std::size_t>(layout.width());
  std::vector<Vec3> dirs(w);
  std::vector<double> omega(w);
  for (int r = 0; r < rows; ++r) {
    layout.row_geometry(y0 + r, dirs, omega);
    const float* row = rgb.data() + static_cast<std::size_t>(r) * w * 3;
    for (std::size_t x = 0; x < w; ++x) {
      if (omega[x] == 0.0) continue;
      const double y = luminance(weights_, row + 3 * x);
      if (y > 0.0) {
        bins_[static_cast<std::size_t>(bin_of(y))] += omega[x];
        flux_ += y * omega[x];
      } else {
        nonpositive_ += omega[x];
      }
    }
  }
}

double LuminanceStats::median() const {
  double total = nonpositive_;
  for (double b : bins_) total += b;
  double seen = nonpositive_;
  if (seen >= 0.5 * total) return 0.0;
  for (int i = 0; i < kBins; ++i) {
    seen += bins_[static_cast<std::size_t>(i)];
    if (seen >= 0.5 * total) return bin_centre(i);
  }
  return 0.0;
}

SunFinder::SunFinder(const Layout& layout, const SunOptions& options, double threshold, double total_flux)
    : layout_(layout),
      options_(options),
      threshold_(threshold),
      total_flux_(total_flux),
      max_solid_angle_(options.max_solid_angle_fraction * kFourPi),
      wraps_(layout.name() == "latlong"),
      prev_(static_cast<std::size_t>(layout.width()), -1),
      cur_(static_cast<std::size_t>(layout.width()), -1) {}

int SunFinder::find(int a) {
  int root = a;
  while (components_[static_cast<std::size_t>(root)].parent != root) root = components_[static_cast<std::size_t>(root)].parent;
  while (components_[static_cast<std::size_t>(a)].parent != root) {
    const int next = components_[static_cast<std::size_t>(a)].parent;
    components_[static_cast<std::size_t>(a)].parent = root;
    a = next;
  }
  return root;
}

void SunFinder::unite(int a, int b) {
  int ra = find(a), rb = find(b);
  if (ra == rb) return;
  // The larger group (then the older label) stays the root, so the result is deterministic.
  Component* ca = &components_[static_cast<std::size_t>(ra)];
  Component* cb = &components_[static_cast<std::size_t>(rb)];
  if (cb->count > ca->count || (cb->count == ca->count && rb < ra)) {
    std::swap(ra, rb);
    std::swap(ca, cb);
  }
  cb->parent = ra;
  ca->count += cb->count;
  ca->omega += cb->omega;
  ca->flux += cb->flux;
  ca->flux_dir = ca->flux_dir + cb->flux_dir;
  for (std::size_t c = 0; c < 3; ++c) ca->rgb_omega[c] += cb->rgb_omega[c];
  ca->too_big = ca->too_big || cb->too_big || ca->omega > max_solid_angle_;
  if (ca->too_big) {
    std::vector<SunTexel>().swap(ca->texels);
  } else {
    ca->texels.insert(ca->texels.end(), cb->texels.begin(), cb->texels.end());
  }
  std::vector<SunTexel>().swap(cb->texels);
}

void SunFinder::add_rows(int y0, int rows, std::span<const float> rgb) {
  const int w = layout_.width();
  const auto uw = static_cast<std::size_t>(w);
  std::vector<Vec3> dirs(uw);
  std::vector<double> omega(uw);
  for (int r = 0; r < rows; ++r) {
    const int y = y0 + r;
    layout_.row_geometry(y, dirs, omega);
    const float* row = rgb.data() + static_cast<std::size_t>(r) * uw * 3;
    std::fill(cur_.begin(), cur_.end(), -1);
    for (int x = 0; x < w; ++x) {
      const auto ux = static_cast<std::size_t>(x);
      const float* px = row + 3 * ux;
      const double lum = luminance(options_.luminance_weights, px);
      if (omega[ux] == 0.0 || !(lum > 0.0) || lum < threshold_) continue;
      ++result_.candidate_texels;
      int label = -1;
      auto consider = [&](int other) {
        if (other < 0) return;
        if (label < 0) {
          label = other;
        } else {
          unite(label, other);
        }
      };
      if (x > 0) consider(cur_[ux - 1]);
      for (int dx = -1; dx <= 1; ++dx) {
        int xx = x + dx;
        if (xx < 0 || xx >= w) {
          if (!wraps_) continue;
          xx = (xx + w) % w;
        }
        consider(prev_[static_cast<std::size_t>(xx)]);
      }
      if (label < 0) {
        label = static_cast<int>(components_.size());
        Component c;
        c.parent = label;
        components_.push_back(std::move(c));
      }
      cur_[ux] = label;
      Component& comp = components_[static_cast<std::size_t>(find(label))];
      comp.count += 1;
      comp.omega += omega[ux];
      comp.flux += lum * omega[ux];
      comp.flux_dir = comp.flux_dir + (lum * omega[ux]) * dirs[ux];
      for (std::size_t c = 0; c < 3; ++c) comp.rgb_omega[c] += static_cast<double>(px[c]) * omega[ux];
      if (!comp.too_big && comp.omega > max_solid_angle_) {
        comp.too_big = true;
        std::vector<SunTexel>().swap(comp.texels);
      }
      if (!comp.too_big) comp.texels.push_back({x, y, dirs[ux], omega[ux], {px[0], px[1], px[2]}});
    }
    if (wraps_ && w > 1 && cur_[0] >= 0 && cur_[uw - 1] >= 0) unite(cur_[0], cur_[uw - 1]);
    finalize_rows_done(prev_, cur_);
    std::swap(prev_, cur_);
  }
}

void SunFinder::finalize_rows_done(const std::vector<int>& previous, const std::vector<int>& current) {
  std::vector<int> live;
  for (int label : current) {
    if (label >= 0) live.push_back(find(label));
  }
  std::sort(live.begin(), live.end());
  for (int label : previous) {
    if (label < 0) continue;
    const int root = find(label);
    if (!std::binary_search(live.begin(), live.end(), root)) finalize(root);
  }
}

void SunFinder::finalize(int root) {
  Component& c = components_[static_cast<std::size_t>(root)];
  if (c.finalized) return;
  c.finalized = true;
  ++result_.components;
  const bool bright_enough = c.flux >= options_.min_flux_fraction * total_flux_;
  if (c.too_big || !bright_enough || c.texels.empty()) {
    std::vector<SunTexel>().swap(c.texels);
    return;
  }
  SunLight light;
  light.direction = normalize(c.flux_dir);
  light.solid_angle = c.omega;
  for (std::size_t k = 0; k < 3; ++k) light.radiance[k] = c.rgb_omega[k] / c.omega;
  light.flux_fraction = c.flux / total_flux_;
  light.texels = std::move(c.texels);
  std::sort(light.texels.begin(), light.texels.end(),
            [](const SunTexel& a, const SunTexel& b) { return a.y != b.y ? a.y < b.y : a.x < b.x; });
  for (const SunTexel& t : light.texels) {
    const double cosine = std::max(0.0, dot(t.dir, light.direction));
    for (std::size_t k = 0; k < 3; ++k) light.irradiance[k] += static_cast<double>(t.rgb[k]) * cosine * t.omega;
  }
  result_.lights.push_back(std::move(light));
}

SunSearch SunFinder::finish() {
  finalize_rows_done(prev_, std::vector<int>(prev_.size(), -1));
  std::fill(prev_.begin(), prev_.end(), -1);
  std::stable_sort(result_.lights.begin(), result_.lights.end(),
                   [](const SunLight& a, const SunLight& b) { return a.flux_fraction > b.flux_fraction; });
  return std::move(result_);
}

}  // namespace shbake::envmap
