// SPDX-License-Identifier: MIT
#include "io/rotation_table_io.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstring>

#include "core/error.h"
#include "core/sha256.h"
#include "io/json_input.h"
#include "io/json_text.h"
#include "io/records.h"

namespace shbake::io {
namespace {

void put_u32(std::string& out, std::size_t at, std::uint32_t v) {
  for (std::size_t b = 0; b < 4; ++b) out[at + b] = static_cast<char>((v >> (8 * b)) & 0xffu);
}

void put_u64(std::string& out, std::size_t at, std::uint64_t v) {
  for (std::size_t b = 0; b < 8; ++b) out[at + b] = static_cast<char>((v >> (8 * b)) & 0xffu);
}

void put_real(std::string& out, std::size_t at, double v, TablePrecision p) {
  if (p == TablePrecision::float64) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    put_u64(out, at, bits);
  } else {
    const auto f = static_cast<float>(v);
    std::uint32_t bits = 0;
    std::memcpy(&bits, &f, sizeof bits);
    put_u32(out, at, bits);
  }
}

std::size_t align(std::size_t n) {
  return (n + kSidecarAlignment - 1) / kSidecarAlignment * kSidecarAlignment;
}

Json convention() {
  Json c = basis_json();
  c["rotation"] =
      "g = D(M) f with g(w) = f(M^T w): the coefficients of the same environment in "
      "coordinates w' = M w; D is block diagonal, D^l_mn maps input coefficient (l, n) to "
      "output (l, m)";
  c["euler"] = "M = Rz(alpha) Ry(beta) Rz(gamma), radians; Rz(t) turns +x towards +y";
  c["zxzxz"] =
      "D(Rz(alpha) Ry(beta) Rz(gamma)) = Dz(alpha) X^T Dz(beta) X Dz(gamma), X = D(Rx(+90 "
      "deg)); Dz(t) on each pair m > 0: g_m = cos(m t) f_m - sin(m t) f_-m, g_-m = sin(m t) "
      "f_m + cos(m t) f_-m; g_0 = f_0";
  c["mirror"] = "det M = -1: D(M) = (-1)^l D(-M) on band l";
  return c;
}

[[noreturn]] void bad_list(const std::string& name, const std::string& what) {
  throw Error(ErrorKind::invalid_input, name + ": reading the rotation list: " + what);
}

// Where each section starts (aligned, after the header); `size` gets the sidecar's bytes.
std::vector<std::size_t> section_offsets(const RotationTableDocument& doc, std::size_t real_bytes, std::size_t& size) {
  std::vector<std::size_t> offsets;
  size = kSidecarHeaderBytes;
  for (const TableSection& s : doc.sections) {
    size = align(size);
    offsets.push_back(size);
    size += static_cast<std::size_t>(s.count()) * (s.is_index ? 4 : real_bytes);
  }
  return offsets;
}

// The binary sidecar: header, then each section at its offset, zero padding between.
std::string sidecar_bytes(const RotationTableDocument& doc, const std::vector<std::size_t>& offsets, std::size_t size,
                          TablePrecision precision, const CancelToken& cancel) {
  const std::size_t real_bytes = precision == TablePrecision::float32 ? 4 : 8;
  std::string bin;
  // Zeroed (the padding) 64 MiB at a time: up to a gigabyte of page faults.
  bin.reserve(size);
  while (bin.size() < size) {
    cancel.check();
    bin.append(std::min(size - bin.size(), std::size_t{1} << 26), '\0');
  }
  std::memcpy(bin.data(), kSidecarMagic, 8);
  put_u32(bin, 8, kSidecarVersion);
  put_u32(bin, 12, static_cast<std::uint32_t>(real_bytes));
  put_u64(bin, 16, size);
  put_u32(bin, 24, static_cast<std::uint32_t>(doc.sections.size()));
  // A value is a few byte stores; a table holds up to 2^27 of them.
  CancelPoll poll(cancel, 16);
  for (std::size_t k = 0; k < doc.sections.size(); ++k) {
    const TableSection& s = doc.sections[k];
    std::size_t at = offsets[k];
    if (s.is_index) {
      for (std::uint32_t v : s.indices) {
        poll.step();
        put_u32(bin, at, v);
        at += 4;
      }
    } else {
      for (double v : s.values) {
        poll.step();
        if (!std::isfinite(v)) {
          throw Error(ErrorKind::internal, "encode_rotation_table: section " + s.name +
                                               " holds a non-finite value");
        }
        put_real(bin, at, v, precision);
        at += real_bytes;
      }
    }
  }
  return bin;
}

Json sections_json(const RotationTableDocument& doc, const std::vector<std::size_t>& offsets,
                   TablePrecision precision) {
  Json sections = Json::array();
  for (std::size_t k = 0; k < doc.sections.size(); ++k) {
    const TableSection& s = doc.sections[k];
    Json e;
    e["name"] = s.name;
    e["type"] = s.is_index ? "uint32" : word_of(table_precisions(), precision);
    e["offset"] = offsets[k];
    e["count"] = s.count();
    e["layout"] = s.layout;
    sections.push_back(std::move(e));
  }
  return sections;
}

Json rotations_json(const std::vector<TableRotation>& rotations) {
  Json rs = Json::array();
  for (const TableRotation& r : rotations) {
    Json e;
    e["name"] = r.name;
    e["rotation"] = r.spec;
    e["matrix"] = matrix_json(r.matrix);
    e["determinant"] = determinant(r.matrix) > 0 ? 1 : -1;
    rs.push_back(std::move(e));
  }
  return rs;
}

Json grid_json(const TableGrid& g) {
  Json e;
  e["type"] = g.type;
  e["resolution"] = g.resolution;
  e["width"] = g.width;
  e["height"] = g.height;
  e["texels"] = static_cast<std::uint64_t>(g.width) * static_cast<std::uint64_t>(g.height);
  e["texel_order"] = "row-major, row 0 at the top, texel (i, j) at index j * width + i";
  e["mapping"] = g.mapping;
  e["tangent_frame"] = g.tangent_frame;
  e["storage"] = g.storage;
  return e;
}

}  // namespace

const WordTable<TablePrecision>& table_precisions() {
  static const WordTable<TablePrecision> table{{"float32", TablePrecision::float32},
                                               {"float64", TablePrecision::float64}};
  return table;
}

EncodedTable encode_rotation_table(const RotationTableDocument& doc, TablePrecision precision,
                                   const std::string& sidecar_name, const CancelToken& cancel) {
  const std::size_t real_bytes = precision == TablePrecision::float32 ? 4 : 8;
  // Offsets first, then the bytes.
  std::size_t size = 0;
  const std::vector<std::size_t> offsets = section_offsets(doc, real_bytes, size);
  EncodedTable out;
  out.sidecar = sidecar_bytes(doc, offsets, size, precision, cancel);
  const std::string digest = sha256_hex(out.sidecar, cancel);

  Json j;
  j["format"] = kRotationTableFormat;
  j["schema_version"] = kRotationTableSchemaVersion;
  j["kind"] = doc.kind;
  j["lmax"] = doc.lmax;
  j["num_coeffs"] = (doc.lmax + 1) * (doc.lmax + 1);
  j["convention"] = convention();
  Json data;
  data["file"] = sidecar_name;
  data["bytes"] = size;
  data["sha256"] = digest;
  data["byte_order"] = "little-endian";
  data["precision"] = word_of(table_precisions(), precision);
  data["header_bytes"] = kSidecarHeaderBytes;
  data["alignment"] = kSidecarAlignment;
  j["data"] = data;
  j["sections"] = sections_json(doc, offsets, precision);
  if (doc.x90_nonzeros > 0) {
    Json x;
    x["nonzeros"] = doc.x90_nonzeros;
    x["sections"] = {"x90_row_start", "x90_column", "x90_value"};
    x["apply"] =
        "(X f)_i = sum over k in [row_start[i], row_start[i+1]) of value[k] f[column[k]]; "
        "X^T = D(Rx(-90 deg)) uses the same entries transposed";
    j["x90"] = std::move(x);
  }
  if (!doc.rotations.empty()) j["rotations"] = rotations_json(doc.rotations);
  if (doc.grid) j["grid"] = grid_json(*doc.grid);
  j["tool"] = tool_json();
  out.json = to_json_text(j);
  return out;
}

std::vector<RotationListEntry> parse_rotation_list(std::string_view text, const std::string& name) {
  const InputJson j = parse_json_input(text, {name, "reading the rotation list"});
  if (!j.is_object()) bad_list(name, "expected a JSON object");
  if (const auto f = j.find("format"); f != j.end()) {
    if (!f->is_string() || f->get<std::string>() != kRotationListFormat) {
      bad_list(name, std::string("field 'format' must be \"") + kRotationListFormat + "\"");
    }
  }
  if (const auto v = j.find("schema_version"); v != j.end()) {
    if (int64_value(*v) != 1) {
      bad_list(name, "unsupported schema_version (this tool reads version 1)");
    }
  }
  const auto rs = j.find("rotations");
  if (rs == j.end() || !rs->is_array() || rs->empty()) {
    bad_list(name, "field 'rotations' must be a non-empty array");
  }
  std::vector<RotationListEntry> out;
  for (std::size_t k = 0; k < rs->size(); ++k) {
    const InputJson& e = (*rs)[k];
    const std::string where = "rotations[" + std::to_string(k) + "]";
    if (!e.is_object()) bad_list(name, where + " must be an object");
    const auto n = e.find("name");
    const auto r = e.find("rotation");
    if (n == e.end() || !n->is_string() || n->get<std::string>().empty()) {
      bad_list(name, where + ".name must be a non-empty string");
    }
    if (r == e.end() || !r->is_string()) bad_list(name, where + ".rotation must be a string");
    out.push_back({n->get<std::string>(), r->get<std::string>()});
  }
  return out;
}

}  // namespace shbake::io
