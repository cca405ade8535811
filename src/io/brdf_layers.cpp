// SPDX-License-Identifier: MIT
#include "io/brdf_layers.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "io/brdf_texture.h"
#include "io/half_range.h"
#include "sh/coeffs.h"

namespace shbake::io {
namespace {

constexpr int kIndexDigits = 4;
constexpr const char* kComponentNames[3] = {"red", "green", "blue"};
constexpr const char* kComponentLetters[3] = {"R", "G", "B"};

std::vector<int> stored_indices(TextureForm form, int lmax) {
  std::vector<int> out;
  for (int l = 0; l <= lmax; ++l) {
    for (int m = form == TextureForm::isotropic ? 0 : -l; m <= l; ++m) out.push_back(sh::sh_index(l, m));
  }
  return out;
}

std::string padded(int v) {
  std::string s = std::to_string(v);
  return std::string(static_cast<std::size_t>(std::max(0, kIndexDigits - static_cast<int>(s.size()))), '0') + s;
}

}  // namespace

int layers_per_component(TextureForm form, int lmax) noexcept {
  const int stored = form == TextureForm::isotropic ? (lmax + 1) * (lmax + 2) / 2 : sh::num_coeffs(lmax);
  return (stored + kLayerChannels - 1) / kLayerChannels;
}

std::vector<BrdfLayer> brdf_texture_layers(TextureForm form, int lmax, int brdf_channels) {
  const std::vector<int> idx = stored_indices(form, lmax);
  std::vector<BrdfLayer> out;
  for (int c = 0; c < brdf_channels; ++c) {
    for (std::size_t first = 0; first < idx.size(); first += kLayerChannels) {
      BrdfLayer layer;
      layer.component = c;
      layer.name = brdf_channels == 1 ? "sh" : std::string(kComponentNames[c]) + "_sh";
      for (std::size_t k = first; k < std::min(first + kLayerChannels, idx.size()); ++k) {
        layer.index[k - first] = idx[k];
        layer.name += '_';
        layer.name += padded(idx[k]);
      }
      out.push_back(std::move(layer));
    }
  }
  return out;
}

std::vector<float> layer_texels(const brdf::LobeTable& table, std::span<const BrdfLayer> layers,
                                PixelType pixel_type, const std::string& path, const CancelToken& cancel) {
  const auto count = static_cast<std::size_t>(table.count);
  CancelPoll poll(cancel, count);  // one step: one channel of one layer
  std::vector<float> out(layers.size() * count * kLayerChannels, 0.0f);
  for (std::size_t k = 0; k < layers.size(); ++k) {
    const BrdfLayer& layer = layers[k];
    for (int ch = 0; ch < kLayerChannels; ++ch) {
      const int i = layer.index[static_cast<std::size_t>(ch)];
      if (i < 0) continue;
      poll.step();
      for (std::size_t e = 0; e < count; ++e) {
        const double v = table.coeff(static_cast<int>(e), i, layer.component);
        const auto f = static_cast<float>(v);
        if (!std::isfinite(f) || (pixel_type == PixelType::half && !fits_half(f))) {
          throw Error(ErrorKind::limit, path + ": coefficient " + std::to_string(i) + " = " +
                                            std::to_string(v) + " does not fit the " +
                                            word_of(pixel_types(), pixel_type) +
                                            " pixel type");
        }
        out[(k * count + e) * kLayerChannels + static_cast<std::size_t>(ch)] = f;
      }
    }
  }
  return out;
}

Json layers_json(std::span<const BrdfLayer> layers, int brdf_channels) {
  Json out = Json::array();
  for (std::size_t k = 0; k < layers.size(); ++k) {
    const BrdfLayer& layer = layers[k];
    Json e;
    e["layer"] = k;
    e["name"] = layer.name;
    e["component"] = brdf_channels == 1 ? "value" : kComponentLetters[layer.component];
    Json rgba = Json::array();
    for (const int i : layer.index) {
      if (i < 0) {
        rgba.push_back(nullptr);
      } else {
        const int l = sh::degree_of_index(i);
        rgba.push_back(Json::array({i, l, i - l * (l + 1)}));
      }
    }
    e["rgba"] = std::move(rgba);
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace shbake::io
