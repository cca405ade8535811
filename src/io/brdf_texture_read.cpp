// SPDX-License-Identifier: MIT
#include "io/brdf_texture_read.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputPart.h>
#include <ImfMultiPartInputFile.h>
#include <half.h>

#include <array>
#include <cstring>
#include <exception>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>

#include "core/error.h"
#include "io/brdf_layers.h"
#include "io/files.h"
#include "io/json_input.h"
#include "io/ktx2.h"
#include "io/merl_file.h"
#include "sh/coeffs.h"

namespace shbake::io {
namespace {

constexpr const char* kStage = "reading the BRDF texture sidecar";
constexpr const char* kLetters[kLayerChannels] = {"R", "G", "B", "A"};

[[noreturn]] void bad(const std::string& path, const std::string& what) {
  throw Error(ErrorKind::invalid_input, path + ": " + kStage + ": " + what);
}

const InputJson& field(const std::string& path, const InputJson& obj, const char* key, const char* where) {
  if (!obj.is_object() || !obj.contains(key)) bad(path, std::string("no \"") + key + "\" in " + where);
  return obj[key];
}

int int_field(const std::string& path, const InputJson& obj, const char* key, const char* where, int lo, int hi) {
  const InputJson& v = field(path, obj, key, where);
  const std::optional<std::int64_t> i = int64_value(v);
  if (!i || *i < lo || *i > hi) {
    bad(path, std::string(where) + "." + key + " must be an integer from " + std::to_string(lo) + " to " +
                  std::to_string(hi) + ", not " + v.dump());
  }
  return static_cast<int>(*i);
}

std::string string_field(const std::string& path, const InputJson& obj, const char* key, const char* where) {
  const InputJson& v = field(path, obj, key, where);
  if (!v.is_string()) bad(path, std::string(where) + "." + key + " must be a string");
  return v.get<std::string>();
}

std::string beside(const std::string& sidecar, const std::string& relative) {
  return (std::filesystem::path(sidecar).parent_path() / relative).string();
}

void parse_material(const std::string& path, const InputJson& m, BrdfSidecar& out) {
  const std::string model = string_field(path, m, "model", "material");
  bool known = false;
  for (const brdf::ModelKind k : {brdf::ModelKind::lambert, brdf::ModelKind::phong, brdf::ModelKind::blinn_phong,
                                  brdf::ModelKind::ggx, brdf::ModelKind::oren_nayar, brdf::ModelKind::measured}) {
    if (brdf::model_name(k) == model) {
      out.model = k;
      known = true;
    }
  }
  if (!known) bad(path, "unknown material model \"" + model + "\"");
  const InputJson& params = field(path, m, "parameters", "material");
  if (!params.is_object()) bad(path, "material.parameters must be an object");
  for (const auto& [name, value] : params.items()) {
    if (value.is_number()) {
      out.parameters.push_back({name, value.get<double>()});
    } else if (value.is_string()) {
      out.parameters.push_back({name, value.get<std::string>()});
    } else {
      bad(path, "material.parameters." + name + " must be a number or a string");
    }
  }
  const InputJson& channels = field(path, m, "channels", "material");
  if (!channels.is_array() || (channels.size() != 1 && channels.size() != 3)) {
    bad(path, "material.channels must list 1 or 3 channels");
  }
  out.channels = static_cast<int>(channels.size());
}

// The layers the sidecar lists must be those io/brdf_layers.h gives for its form and lmax.
void check_layers(const std::string& path, const InputJson& layers, const BrdfSidecar& s) {
  const std::vector<BrdfLayer> expected = brdf_texture_layers(s.form, s.lmax, s.channels);
  if (!layers.is_array() || layers.size() != expected.size()) {
    bad(path, "\"layers\" must list the " + std::to_string(expected.size()) + " layers of lmax " +
                  std::to_string(s.lmax));
  }
  for (std::size_t k = 0; k < expected.size(); ++k) {
    if (!layers[k].is_object() || !layers[k].contains("name") || layers[k]["name"] != expected[k].name) {
      bad(path, "layer " + std::to_string(k) + " must be named " + expected[k].name);
    }
  }
}

template <class T>
T read_le(const std::string& b, std::size_t at) {
  T v{};
  std::memcpy(&v, b.data() + at, sizeof(T));
  return v;
}

// The layer texels (layers x H x W x 4 floats) of a KTX2 array as io/ktx2.h writes it.
void read_ktx2_layers(const BrdfSidecar& s, const std::vector<BrdfLayer>& layers,
                      const std::function<void(std::size_t, const float*)>& take, const CancelToken& cancel) {
  const std::string& path = s.texture_path;
  const std::string b = read_text_file(path, cancel);
  static constexpr unsigned char kId[12] = {0xAB, 'K', 'T', 'X', ' ', '2', '0', 0xBB, '\r', '\n', 0x1A, '\n'};
  const auto fail = [&](const std::string& what) {
    throw Error(ErrorKind::invalid_input, path + ": reading the BRDF texture layers: " + what);
  };
  if (b.size() < 104 || std::memcmp(b.data(), kId, 12) != 0) fail("not a KTX2 file");
  const bool is_half = s.pixel_type == PixelType::half;
  const std::uint32_t want = is_half ? kVkFormatR16G16B16A16Sfloat : kVkFormatR32G32B32A32Sfloat;
  if (read_le<std::uint32_t>(b, 12) != want) {
    fail("vkFormat " + std::to_string(read_le<std::uint32_t>(b, 12)) + ", the sidecar's pixel type needs " +
         std::to_string(want));
  }
  const auto w = read_le<std::uint32_t>(b, 20), h = read_le<std::uint32_t>(b, 24), n = read_le<std::uint32_t>(b, 32);
  if (w != static_cast<std::uint32_t>(s.width) || h != static_cast<std::uint32_t>(s.height) ||
      n != layers.size()) {
    fail(std::to_string(w) + " x " + std::to_string(h) + " texels in " + std::to_string(n) + " layers, the sidecar says " +
         std::to_string(s.width) + " x " + std::to_string(s.height) + " in " + std::to_string(layers.size()));
  }
  if (read_le<std::uint32_t>(b, 40) > 1 || read_le<std::uint32_t>(b, 44) != 0) {
    fail("expected one mip level and no supercompression");
  }
  const std::size_t texel = is_half ? 8 : 16;
  const std::size_t per_layer = std::size_t{w} * h * 4;
  const auto offset = read_le<std::uint64_t>(b, 80), length = read_le<std::uint64_t>(b, 88);
  if (length != per_layer * n * (texel / 4) || offset > b.size() || length > b.size() - offset) {
    fail("the level's data does not fit the file");
  }
  std::vector<float> values(per_layer);
  for (std::size_t k = 0; k < n; ++k) {
    cancel.check();
    const std::size_t base = offset + k * per_layer * (texel / 4);
    for (std::size_t i = 0; i < per_layer; ++i) {
      if (is_half) {
        Imath::half v;
        v.setBits(read_le<std::uint16_t>(b, base + 2 * i));
        values[i] = static_cast<float>(v);
      } else {
        values[i] = read_le<float>(b, base + 4 * i);
      }
    }
    take(k, values.data());
  }
}

void read_exr_layers(const BrdfSidecar& s, const std::vector<BrdfLayer>& layers,
                     const std::function<void(std::size_t, const float*)>& take, const CancelToken& cancel) {
  const std::string& path = s.texture_path;
  const auto fail = [&](const std::string& what) {
    throw Error(ErrorKind::invalid_input, path + ": reading the BRDF texture layers: " + what);
  };
  std::unique_ptr<Imf::MultiPartInputFile> file;
  try {
    file = std::make_unique<Imf::MultiPartInputFile>(path.c_str());
  } catch (const std::exception& e) {
    fail(std::string("not an OpenEXR image (") + e.what() + ")");
  }
  if (static_cast<std::size_t>(file->parts()) != layers.size()) {
    fail(std::to_string(file->parts()) + " parts, the sidecar lists " + std::to_string(layers.size()) + " layers");
  }
  const std::size_t texels = static_cast<std::size_t>(s.width) * static_cast<std::size_t>(s.height);
  std::vector<float> values(texels * kLayerChannels);
  const Imf::PixelType type = s.pixel_type == PixelType::half ? Imf::HALF : Imf::FLOAT;
  for (std::size_t k = 0; k < layers.size(); ++k) {
    cancel.check();
    try {
      Imf::InputPart part(*file, static_cast<int>(k));
      const Imf::Header& header = part.header();
      const Imath::Box2i dw = header.dataWindow();
      if (dw.max.x - dw.min.x + 1 != s.width || dw.max.y - dw.min.y + 1 != s.height) {
        fail("part " + std::to_string(k) + " is not " + std::to_string(s.width) + " x " + std::to_string(s.height));
      }
      Imf::FrameBuffer fb;
      for (int c = 0; c < kLayerChannels; ++c) {
        const std::string name = layers[k].name + "." + kLetters[c];
        const Imf::Channel* ch = header.channels().findChannel(name);
        if (ch == nullptr || ch->type != type) {
          fail("part " + std::to_string(k) + " has no " + word_of(pixel_types(), s.pixel_type) +
               " channel " + name);
        }
        char* origin = reinterpret_cast<char*>(values.data() + c) -
                       (static_cast<std::ptrdiff_t>(dw.min.y) * s.width + dw.min.x) * kLayerChannels *
                           static_cast<std::ptrdiff_t>(sizeof(float));
        fb.insert(name, Imf::Slice(Imf::FLOAT, origin, sizeof(float) * kLayerChannels,
                                   sizeof(float) * kLayerChannels * static_cast<std::size_t>(s.width)));
      }
      part.setFrameBuffer(fb);
      part.readPixels(dw.min.y, dw.max.y);
    } catch (const Error&) {
      throw;
    } catch (const std::exception& e) {
      fail("part " + std::to_string(k) + ": " + e.what());
    }
    take(k, values.data());
  }
}

}  // namespace

BrdfSidecar read_brdf_sidecar(const std::string& path) {
  const std::string text = read_json_file({path, kStage});
  const InputJson j = parse_json_input(text, {path, kStage});
  BrdfSidecar s;
  s.path = path;
  s.sha256 = sha256_file(path);
  if (!j.is_object() || !j.contains("format") || j["format"] != kBrdfTextureFormat) {
    bad(path, std::string("not a BRDF texture sidecar (expected \"format\": \"") + kBrdfTextureFormat +
                  "\", as shbake brdf writes)");
  }
  if (!j.contains("schema_version") || j["schema_version"] != kBrdfTextureSchemaVersion) {
    bad(path, "schema_version must be " + std::to_string(kBrdfTextureSchemaVersion));
  }
  const auto form = value_of(texture_forms(), string_field(path, j, "form", "the sidecar"));
  if (!form) bad(path, "form must be " + word_list(texture_forms()));
  s.form = *form;
  s.lmax = int_field(path, j, "lmax", "the sidecar", 0, sh::kMaxLmax);
  const InputJson& tex = field(path, j, "texture", "the sidecar");
  s.width = int_field(path, tex, "width", "texture", 1, 65536);
  s.height = int_field(path, tex, "height", "texture", 1, 65536);
  const auto pixel = value_of(pixel_types(), string_field(path, tex, "pixel_type", "texture"));
  if (!pixel) bad(path, "texture.pixel_type must be " + word_list(pixel_types()));
  s.pixel_type = *pixel;
  const InputJson& files = field(path, tex, "files", "texture");
  if (!files.is_array() || files.empty()) bad(path, "texture.files must list the layers' files");
  const std::string file = string_field(path, files[0], "file", "texture.files[0]");
  const std::string container = string_field(path, files[0], "container", "texture.files[0]");
  if (container != "openexr" && container != "ktx2") bad(path, "texture.files[0].container must be openexr or ktx2");
  s.container = container == "ktx2" ? TextureContainer::ktx2 : TextureContainer::exr;
  s.texture_path = beside(path, file);
  parse_material(path, field(path, j, "material", "the sidecar"), s);
  check_layers(path, field(path, j, "layers", "the sidecar"), s);
  const InputJson& tol = field(path, field(path, j, "quadrature", "the sidecar"), "tolerance", "quadrature");
  if (!tol.is_number() || !(tol.get<double>() > 0.0)) bad(path, "quadrature.tolerance must be a positive number");
  s.quadrature_tolerance = tol.get<double>();
  return s;
}

std::int64_t brdf_layers_memory(const BrdfSidecar& s) noexcept {
  const std::int64_t texels = std::int64_t{s.width} * s.height;
  const std::int64_t coeffs = texels * sh::num_coeffs(s.lmax) * s.channels;
  const std::int64_t layers = layers_per_component(s.form, s.lmax) * std::int64_t{s.channels};
  const std::int64_t file = s.container == TextureContainer::ktx2
                                ? layers * texels * kLayerChannels * (s.pixel_type == PixelType::half ? 2 : 4)
                                : 0;
  return coeffs * 8 + file + texels * kLayerChannels * 4;
}

brdf::LobeTable read_brdf_layers(const BrdfSidecar& s, const CancelToken& cancel) {
  if (s.form != TextureForm::paraboloid) {
    throw Error(ErrorKind::unsupported, s.path + ": the BRDF texture is of the isotropic form; shading it needs the "
                                                 "paraboloid form (shbake brdf --form paraboloid)");
  }
  check_input_file(s.texture_path);
  const std::vector<BrdfLayer> layers = brdf_texture_layers(s.form, s.lmax, s.channels);
  brdf::LobeTable t;
  t.lmax = s.lmax;
  t.channels = s.channels;
  t.count = s.width * s.height;
  const int n = sh::num_coeffs(s.lmax);
  t.coeffs.assign(static_cast<std::size_t>(t.count) * static_cast<std::size_t>(n * s.channels), 0.0);
  const auto take = [&](std::size_t k, const float* values) {
    const BrdfLayer& layer = layers[k];
    for (int c = 0; c < kLayerChannels; ++c) {
      const int i = layer.index[static_cast<std::size_t>(c)];
      if (i < 0) continue;
      for (int e = 0; e < t.count; ++e) {
        t.coeffs[(static_cast<std::size_t>(e) * static_cast<std::size_t>(n) + static_cast<std::size_t>(i)) *
                     static_cast<std::size_t>(s.channels) +
                 static_cast<std::size_t>(layer.component)] =
            values[static_cast<std::size_t>(e) * kLayerChannels + static_cast<std::size_t>(c)];
      }
    }
  };
  if (s.container == TextureContainer::ktx2) {
    read_ktx2_layers(s, layers, take, cancel);
  } else {
    read_exr_layers(s, layers, take, cancel);
  }
  return t;
}

brdf::Material sidecar_material(const BrdfSidecar& s) {
  const auto number = [&](const char* name) {
    for (const auto& p : s.parameters) {
      if (p.name == name) {
        if (const double* v = std::get_if<double>(&p.value)) return *v;
      }
    }
    bad(s.path, std::string("material.parameters needs the number ") + name);
  };
  const auto text = [&](const char* name) {
    for (const auto& p : s.parameters) {
      if (p.name == name) {
        if (const std::string* v = std::get_if<std::string>(&p.value)) return *v;
      }
    }
    bad(s.path, std::string("material.parameters needs the string ") + name);
  };
  switch (s.model) {
    case brdf::ModelKind::lambert:
      return brdf::Material(brdf::LambertParams{number("albedo")});
    case brdf::ModelKind::phong:
      return brdf::Material(brdf::PhongParams{number("exponent"), number("albedo")});
    case brdf::ModelKind::blinn_phong:
      return brdf::Material(brdf::BlinnPhongParams{number("exponent"), number("albedo")});
    case brdf::ModelKind::ggx:
      return brdf::Material(brdf::GgxParams{number("alpha"), number("f0")});
    case brdf::ModelKind::oren_nayar:
      return brdf::Material(brdf::OrenNayarParams{number("sigma_rad"), number("albedo")});
    case brdf::ModelKind::measured:
      break;
  }
  brdf::MeasuredParams p;
  p.source = text("source");
  const std::string table = beside(s.path, p.source);
  check_input_file(table);
  p.sha256 = sha256_file(table);
  if (p.sha256 != text("sha256")) {
    bad(s.path, "the measured table " + table + " is not the one the texture was baked from (sha256 " + p.sha256 +
                    ", the sidecar records " + text("sha256") + ")");
  }
  p.table = std::make_shared<const brdf::MerlTable>(read_merl(table));
  p.lookup = value_of(brdf::merl_lookups(), text("lookup")).value_or(brdf::MerlLookup::linear);
  return brdf::Material(p);
}

}  // namespace shbake::io
