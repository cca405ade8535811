// SPDX-License-Identifier: MIT
// The files of a BRDF coefficient texture: its layers as a multi-part OpenEXR image and/or
// a KTX2 texture array, and the sidecar's description of them (io/brdf_texture.h).
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>
#include <vector>

#include "core/version.h"
#include "io/brdf_layers.h"
#include "io/brdf_texture.h"
#include "io/exr_parts.h"
#include "io/ktx2.h"

namespace shbake::io {
namespace {

constexpr const char* kLetters[kLayerChannels] = {"R", "G", "B", "A"};

Json file_json(const std::string& file, TextureContainer container, PixelType pixel_type) {
  Json f;
  f["file"] = file;
  if (container == TextureContainer::exr) {
    f["container"] = "openexr";
    f["layout"] =
        "multi-part: part k holds layer k, named as the layer, with channels NAME.R, NAME.G, "
        "NAME.B, NAME.A; scanlines, rows from the top";
    f["compression"] = "zip";
  } else {
    f["container"] = "ktx2";
    f["layout"] =
        "texture array: array layer k holds layer k; one mip level, no supercompression, "
        "KTXorientation rd (the first row is the top)";
    f["vk_format"] = pixel_type == PixelType::half ? "VK_FORMAT_R16G16B16A16_SFLOAT"
                                                   : "VK_FORMAT_R32G32B32A32_SFLOAT";
  }
  return f;
}

std::string encode_exr(const std::string& path, const std::string& sidecar, const BrdfTextureDocument& doc,
                       std::span<const BrdfLayer> layers, std::span<const float> texels, const CancelToken& cancel) {
  const auto per_layer = static_cast<std::size_t>(doc.width) * static_cast<std::size_t>(doc.height) * kLayerChannels;
  ExrPartsImage image;
  image.width = doc.width;
  image.height = doc.height;
  image.half = doc.pixel_type == PixelType::half;
  for (std::size_t k = 0; k < layers.size(); ++k) {
    ExrPart part;
    part.name = layers[k].name;
    for (const char* c : kLetters) part.channels.push_back(layers[k].name + "." + c);
    part.pixels = texels.subspan(k * per_layer, per_layer);
    image.parts.push_back(std::move(part));
  }
  image.string_attributes = {{"shbake:format", kBrdfTextureFormat}, {"shbake:sidecar", sidecar}};
  image.int_attributes = {{"shbake:schema_version", kBrdfTextureSchemaVersion}, {"shbake:lmax", doc.table->lmax}};
  image.part_index_attribute = "shbake:layer";
  image.cancel = cancel;
  return encode_exr_parts(path, image);
}

std::string encode_ktx2(const std::string& path, const std::string& sidecar, const BrdfTextureDocument& doc,
                        std::span<const BrdfLayer> layers, std::span<const float> texels) {
  Ktx2Array t;
  t.width = doc.width;
  t.height = doc.height;
  t.layers = static_cast<int>(layers.size());
  t.texel = doc.pixel_type == PixelType::half ? Ktx2Texel::rgba16f : Ktx2Texel::rgba32f;
  t.texels = texels;
  t.writer = std::string(kToolName) + " " + kToolVersion;
  t.metadata = {{"shbake:format", kBrdfTextureFormat}, {"shbake:sidecar", sidecar}};
  return encode_ktx2_array(path, t);
}

}  // namespace

TextureContainer container_for(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".ktx2" ? TextureContainer::ktx2 : TextureContainer::exr;
}

Json texture_json(const BrdfTextureDocument& doc) {
  const int lmax = doc.table->lmax;
  Json tex;
  tex["width"] = doc.width;
  tex["height"] = doc.height;
  tex["pixel_type"] = word_of(pixel_types(), doc.pixel_type);
  tex["layers"] = layers_per_component(doc.form, lmax) * doc.table->channels;
  tex["layers_per_component"] = layers_per_component(doc.form, lmax);
  Json files = Json::array();
  files.push_back(file_json(doc.texture_file, container_for(doc.texture_file), doc.pixel_type));
  if (!doc.ktx2_file.empty()) files.push_back(file_json(doc.ktx2_file, TextureContainer::ktx2, doc.pixel_type));
  tex["files"] = std::move(files);
  return tex;
}

BrdfTextureFiles encode_brdf_texture(const BrdfTexturePaths& paths, const BrdfTextureDocument& doc,
                                     const CancelToken& cancel) {
  BrdfTextureFiles files;
  files.sidecar = format_brdf_sidecar(doc);
  const brdf::LobeTable& t = *doc.table;
  const std::vector<BrdfLayer> layers = brdf_texture_layers(doc.form, t.lmax, t.channels);
  const std::vector<float> texels = layer_texels(t, layers, doc.pixel_type, paths.texture, cancel);
  const auto encode = [&](const std::string& path, TextureContainer container) {
    const std::string sidecar = path_relative_to(paths.sidecar, path);
    cancel.check();
    return container == TextureContainer::ktx2 ? encode_ktx2(path, sidecar, doc, layers, texels)
                                               : encode_exr(path, sidecar, doc, layers, texels, cancel);
  };
  files.texture = encode(paths.texture, container_for(paths.texture));
  if (!paths.ktx2.empty()) files.ktx2 = encode(paths.ktx2, TextureContainer::ktx2);
  return files;
}

}  // namespace shbake::io
