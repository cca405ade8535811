// SPDX-License-Identifier: MIT
#include "io/info_report.h"

#include <algorithm>
#include <array>
#include <cstdio>

#include "core/text.h"
#include "io/coeff_json.h"
#include "io/json_text.h"
#include "io/records.h"

namespace shbake::io {
namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

Json image_json(const ImageHeader& h) {
  Json image;
  image["format"] = h.format_name;
  image["compression"] = h.compression;
  image["decoder"] = h.decoder;
  image["width"] = h.width;
  image["height"] = h.height;
  image["subimage"] = h.subimage;
  image["subimage_count"] = h.subimage_count;
  image["subimage_name"] = h.subimage_name;
  image["miplevels"] = h.miplevel_count;
  image["tiled"] = h.tiled;
  if (h.tiled) {
    image["tile_width"] = h.tile_width;
    image["tile_height"] = h.tile_height;
  }
  image["texture_format"] = h.texture_format;
  Json channels = Json::array();
  for (std::size_t c = 0; c < h.channel_names.size(); ++c) {
    Json ch;
    ch["name"] = h.channel_names[c];
    ch["type"] = h.channel_types[c];
    channels.push_back(std::move(ch));
  }
  image["channels"] = std::move(channels);
  image["channel_mapping"] = h.channel_mapping;
  image["channel_model"] = h.channel_model;
  if (h.integer_divisor != 0) image["integer_divisor"] = h.integer_divisor;
  if (h.value_divisor != std::array<double, 3>{1.0, 1.0, 1.0}) {
    image["value_divisor"] = Json::array({h.value_divisor[0], h.value_divisor[1], h.value_divisor[2]});
  }
  image["orientation"] = h.orientation;
  image["layer"] = h.layer;
  image["layers"] = h.layers;
  return image;
}

Json layout_json(const InfoDocument& info) {
  Json layout;
  if (info.layout.name.empty()) {
    layout["name"] = nullptr;
    layout["error"] = info.layout.error;
  } else {
    layout["name"] = info.layout.name;
    layout["source"] = info.layout.source;
    layout["reason"] = info.layout.reason;
    if (!info.layout.cube_convention.empty()) layout["cube_convention"] = info.layout.cube_convention;
  }
  return layout;
}

Json statistics_json(const InfoDocument& info) {
  Json stats;
  stats["texels"] = info.texels;
  stats["nan_texels"] = info.nan_texels;
  stats["inf_texels"] = info.inf_texels;
  stats["negative_texels"] = info.negative_texels;
  Json per = Json::array();
  const char* names[3] = {"R", "G", "B"};
  for (std::size_t c = 0; c < 3; ++c) {
    const ChannelStats& s = info.channels[c];
    Json ch;
    ch["channel"] = names[c];
    ch["source"] = s.source;
    ch["finite"] = s.finite;
    ch["nan"] = s.nan;
    ch["inf"] = s.inf;
    ch["negative"] = s.negative;
    if (s.finite > 0) {
      ch["min"] = s.min;
      ch["max"] = s.max;
      ch["mean"] = s.mean;
    } else {
      ch["min"] = ch["max"] = ch["mean"] = nullptr;
    }
    per.push_back(std::move(ch));
  }
  stats["channels"] = std::move(per);
  return stats;
}

Json radiance_json(const InfoDocument& info) {
  Json radiance;
  if (info.weighted_mean) {
    radiance["weighted_mean"] = *info.weighted_mean;
  } else {
    radiance["weighted_mean"] = nullptr;
  }
  radiance["solid_angle_sum"] = info.solid_angle_sum;
  radiance["texels"] = info.weighted_texels;
  radiance["definition"] =
      "sum of L dOmega / sum of dOmega over texels with finite R, G, B after the texel "
      "policy, exact texel solid angles of the layout";
  return radiance;
}

}  // namespace

std::string format_info_json(const InfoDocument& info) {
  Json j;
  j["format"] = kInfoFormat;
  j["schema_version"] = kInfoSchemaVersion;
  Json files = Json::array();
  for (const std::string& f : info.files) files.push_back(portable_path(f));
  j["files"] = files;
  j["image"] = image_json(info.header);
  j["layout"] = layout_json(info);
  Json cs;
  cs["name"] = info.color_space.name;
  cs["source"] = info.color_space.source;
  cs["working"] = info.color_space.working;
  cs["conversion"] = info.color_space.conversion;
  j["color_space"] = std::move(cs);
  j["statistics"] = statistics_json(info);
  j["radiance"] = radiance_json(info);
  j["tool"] = tool_json();
  return to_json_text(j);
}

std::string format_info_text(const InfoDocument& info) {
  const ImageHeader& h = info.header;
  std::string out;
  auto line = [&](const std::string& key, const std::string& value) {
    std::string k = key + ":";
    k.resize(std::max<std::size_t>(k.size() + 1, 16), ' ');
    out += k + printable(value) + "\n";  // names from the file may hold control characters
  };
  for (std::size_t k = 0; k < info.files.size(); ++k) {
    line(info.files.size() == 1 ? "file" : "face " + std::to_string(k), info.files[k]);
  }
  std::string image = h.format_name + ", " + std::to_string(h.width) + "x" + std::to_string(h.height);
  if (!h.compression.empty()) image += ", " + h.compression;
  image += h.tiled ? ", tiled " + std::to_string(h.tile_width) + "x" + std::to_string(h.tile_height)
                   : ", scanline";
  if (h.miplevel_count > 1) image += ", " + std::to_string(h.miplevel_count) + " MIP levels (reads 0)";
  image += ", subimage " + std::to_string(h.subimage) + " of " + std::to_string(h.subimage_count);
  if (!h.subimage_name.empty()) image += " '" + h.subimage_name + "'";
  line("image", image);
  line("decoder", h.decoder);
  std::string channels;
  for (std::size_t c = 0; c < h.channel_names.size(); ++c) {
    channels += (c ? ", " : "") + h.channel_names[c] + " " + h.channel_types[c];
  }
  line("channels", channels + " (R,G,B from " + h.channel_mapping + ", " + h.channel_model + ")");
  if (h.orientation != 1) line("orientation", std::to_string(h.orientation) + " (applied)");
  if (h.value_divisor != std::array<double, 3>{1.0, 1.0, 1.0}) {
    line("divided by", number(h.value_divisor[0]) + ", " + number(h.value_divisor[1]) + ", " +
                           number(h.value_divisor[2]) + " (R, G, B: the header's EXPOSURE/COLORCORR)");
  }
  if (!h.layers.empty()) {
    std::string layers;
    for (const auto& l : h.layers) layers += (layers.empty() ? "" : ", ") + l;
    line("layers", layers + (h.layer.empty() ? "" : " (reading " + h.layer + ")"));
  }
  if (info.layout.name.empty()) {
    line("layout", "unknown: " + info.layout.error);
  } else {
    std::string l = info.layout.name + " (" + info.layout.reason;
    if (!info.layout.cube_convention.empty()) l += ", " + info.layout.cube_convention + " faces";
    line("layout", l + ")");
  }
  line("colour space", info.color_space.name + " (" + info.color_space.source + "), working " +
                           info.color_space.working + " (conversion " +
                           info.color_space.conversion + ")");
  line("texels", std::to_string(info.texels) + "; NaN " + std::to_string(info.nan_texels) +
                     ", Inf " + std::to_string(info.inf_texels) + ", negative " +
                     std::to_string(info.negative_texels));
  out += "channel  source       min          max          mean         NaN      Inf      negative\n";
  const char* names[3] = {"R", "G", "B"};
  for (std::size_t c = 0; c < 3; ++c) {
    const ChannelStats& s = info.channels[c];
    char buf[256];
    const bool any = s.finite > 0;
    std::snprintf(buf, sizeof buf, "%-8s %-12s %-12s %-12s %-12s %-8lld %-8lld %lld\n", names[c],
                  s.source.c_str(), any ? number(s.min).c_str() : "-",
                  any ? number(s.max).c_str() : "-", any ? number(s.mean).c_str() : "-",
                  static_cast<long long>(s.nan), static_cast<long long>(s.inf),
                  static_cast<long long>(s.negative));
    out += buf;
  }
  if (info.weighted_mean) {
    const auto& m = *info.weighted_mean;
    line("mean radiance", number(m[0]) + ", " + number(m[1]) + ", " + number(m[2]) +
                              " (R, G, B; solid-angle weighted over " +
                              number(info.solid_angle_sum) + " sr)");
  } else {
    line("mean radiance", "unknown (needs the layout)");
  }
  return out;
}

}  // namespace shbake::io
