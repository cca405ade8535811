// SPDX-License-Identifier: MIT
#include "bake/verify.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/axes.h"
#include "core/constants.h"
#include "core/error.h"
#include "core/rotation.h"
#include "io/color.h"
#include "io/files.h"
#include "io/json_limits.h"
#include "sh/evaluate.h"
#include "sh/irradiance.h"
#include "sh/sphere_min.h"

namespace shbake::bake {
namespace {

constexpr std::size_t kNormalPart = 256;  // normals per part of the parallel comparison
constexpr std::size_t kEvalPiece = 64;    // directions per many-direction evaluation

std::optional<io::MinimumRecord> minimum_of(const sh::ShCoeffs& f, const Exec& exec) {
  if (f.lmax() > sh::kMaxMinimumLmax) return std::nullopt;
  const std::vector<sh::SphereMinimum> found = sh::sphere_minimum(f, exec);
  io::MinimumRecord rec;
  for (std::size_t c = 0; c < 3; ++c) {
    rec.value[c] = found[c].value;
    rec.direction[c] = found[c].direction;
  }
  return rec;
}

io::Rgb3 relative_difference(const sh::ShCoeffs& c, const sh::ShCoeffs& p) {
  io::Rgb3 out{};
  for (int ch = 0; ch < 3; ++ch) {
    double diff = 0.0, norm = 0.0;
    for (int i = 0; i < c.size(); ++i) {
      const double d = c(i, ch) - p(i, ch);
      diff += d * d;
      norm += p(i, ch) * p(i, ch);
    }
    out[static_cast<std::size_t>(ch)] = norm > 0.0 ? std::sqrt(diff / norm) : std::sqrt(diff);
  }
  return out;
}

std::string space_hint(const std::string& what, const std::string& option, const std::string& file_value,
                       const std::string& map_value, const ShFile& file, const MapInput& input) {
  return file.path + ": checking against " + input.path + ": the file's " + what + " colour space is " +
         file_value + " but the map reads as " + map_value + "; give " + option + " " + file_value +
         " to read the map as the file was made";
}

}  // namespace

Mat3 ShFile::frame() const {
  const Mat3 a = axes_matrix(Axes::parse(axes));
  return frame_rotation ? *frame_rotation * a : a;
}

FileFunction::FileFunction(const ShFile& file)
    : basis_(file.coeffs.lmax()), stored_(file.coeffs), irradiance_(file.coeffs), lights_(file.lights) {
  if (file.radiance()) {
    radiance_ = file.coeffs;
    irradiance_ = sh::irradiance_from_radiance(file.coeffs);
  } else if (file.kind == io::kKindIrradianceOverPi) {
    for (double& v : irradiance_.data()) v *= kPi;
  }
}

std::array<double, 3> FileFunction::stored(Vec3 d, std::span<double> scratch) const noexcept {
  std::array<double, 3> out{};
  sh::evaluate(stored_, basis_, d, scratch, out);
  return out;
}

std::array<double, 3> FileFunction::irradiance(Vec3 n, std::span<double> scratch) const noexcept {
  std::array<double, 3> out{};
  sh::evaluate(irradiance_, basis_, n, scratch, out);
  for (const io::LightRecord& l : lights_) {
    const double k = dot(n, l.direction);
    if (k <= 0.0) continue;
    for (std::size_t c = 0; c < 3; ++c) out[c] += l.irradiance[c] * k;
  }
  return out;
}

namespace {

void evaluate_rgb(const sh::ShCoeffs& c, const sh::Basis& basis, std::span<const Vec3> d,
                  std::span<std::array<double, 3>> out) {
  std::vector<double> values(3 * d.size());
  sh::evaluate(c, basis, d, values);
  for (std::size_t k = 0; k < d.size(); ++k) out[k] = {values[3 * k], values[3 * k + 1], values[3 * k + 2]};
}

}  // namespace

void FileFunction::stored(std::span<const Vec3> d, std::span<std::array<double, 3>> out) const {
  evaluate_rgb(stored_, basis_, d, out);
}

void FileFunction::irradiance(std::span<const Vec3> n, std::span<std::array<double, 3>> out) const {
  evaluate_rgb(irradiance_, basis_, n, out);
  for (std::size_t k = 0; k < n.size(); ++k) {
    for (const io::LightRecord& l : lights_) {
      const double cosine = dot(n[k], l.direction);
      if (cosine <= 0.0) continue;
      for (std::size_t c = 0; c < 3; ++c) out[k][c] += l.irradiance[c] * cosine;
    }
  }
}

MapPass read_map_in_frame(const MapInput& input, int lmax, const ShFile* file, int max_level,
                          const Exec& exec, const TexelObserver& observer) {
  envmap::ProjectOptions options;
  options.lmax = lmax;
  options.exec = exec;
  Mat3 frame = Mat3::identity();
  if (file) {
    const io::ColorContext colour(input.color);
    if (!file->color_space.working.empty() && colour.working_space() != file->color_space.working) {
      throw Error(ErrorKind::invalid_input, space_hint("working", "--working-colorspace", file->color_space.working,
                                                       colour.working_space(), *file, input));
    }
    options.axes = Axes::parse(file->axes);
    if (file->frame_rotation) options.rotation = *file->frame_rotation;
    frame = file->frame();
  }
  std::optional<envmap::IrradianceReference> reference;
  std::vector<Vec3> base, framed;
  std::vector<double> omega;
  ProjectedMap projected = project_map(
      input, options, {}, [&](const envmap::Layout& layout, int y0, int rows, std::span<const float> rgb) {
        const int width = layout.width();
        if (!reference) {
          const std::int64_t texels = std::int64_t{width} * std::int64_t{layout.height()};
          reference.emplace(envmap::IrradianceReference::level_for(texels, max_level));
        }
        const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(rows);
        base.resize(n);
        framed.resize(n);
        omega.resize(n);
        parallel_for(exec, static_cast<std::size_t>(rows), [&](std::size_t r) {
          const std::size_t at = r * static_cast<std::size_t>(width);
          const auto w = static_cast<std::size_t>(width);
          layout.row_geometry(y0 + static_cast<int>(r), std::span(base).subspan(at, w),
                              std::span(omega).subspan(at, w));
          for (std::size_t i = at; i < at + w; ++i) framed[i] = frame * base[i];
        });
        reference->add(base, omega, rgb, exec);
        if (observer) observer(width, base, framed, omega, rgb);
      });
  if (file && !file->color_space.input.empty() &&
      projected.document.color_space.input != file->color_space.input) {
    throw Error(ErrorKind::invalid_input, space_hint("input", "--input-colorspace", file->color_space.input,
                                                     projected.document.color_space.input, *file, input));
  }
  if (!reference) reference.emplace(0);
  reference->finish();
  return {std::move(projected), std::move(*reference)};
}

std::vector<Vec3> fibonacci_sphere(int count) {
  std::vector<Vec3> dirs;
  dirs.reserve(static_cast<std::size_t>(std::max(count, 0)));
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < count; ++k) {
    const double z = 1.0 - (2.0 * k + 1.0) / count;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden * k;
    dirs.push_back({r * std::cos(phi), r * std::sin(phi), z});
  }
  return dirs;
}

namespace {

// The radiance error's sums: per row, added in row order.
struct RadianceSums {
  struct Row {
    std::array<double, 3> err{}, map{};
    double omega = 0.0;
  };
  std::array<double, 3> err{}, map{};
  double omega = 0.0;
  std::vector<Row> rows;
};

// Adds each strip's (L - f)^2 dOmega, L^2 dOmega and dOmega to `sums`.
TexelObserver radiance_observer(const FileFunction& fn, const Exec& exec, RadianceSums& sums) {
  return [&fn, &exec, &sums](int width, std::span<const Vec3>, std::span<const Vec3> framed,
                             std::span<const double> omega, std::span<const float> rgb) {
    const std::size_t w = static_cast<std::size_t>(width);
    const std::size_t count = framed.size() / w;
    sums.rows.assign(count, RadianceSums::Row{});
    parallel_for(exec, count, [&](std::size_t r) {
      // An evaluation is 4 n multiply-adds: a row at lmax 2800 is seconds of work, so the
      // row goes in pieces of kEvalPiece texels, with a poll after each.
      CancelPoll poll(exec.cancel, 4 * kEvalPiece * static_cast<std::size_t>(fn.scratch_size()));
      RadianceSums::Row& s = sums.rows[r];
      std::vector<Vec3> dirs;
      for (std::size_t i = r * w; i < (r + 1) * w; ++i) {
        if (omega[i] != 0.0) dirs.push_back(framed[i]);
      }
      std::vector<std::array<double, 3>> f(dirs.size());
      for (std::size_t k0 = 0; k0 < dirs.size(); k0 += kEvalPiece) {
        const std::size_t n = std::min(kEvalPiece, dirs.size() - k0);
        fn.stored(std::span(dirs).subspan(k0, n), std::span(f).subspan(k0, n));
        poll.step();
      }
      // Added in row order, texels of zero solid angle skipped.
      std::size_t k = 0;
      for (std::size_t i = r * w; i < (r + 1) * w; ++i) {
        if (omega[i] == 0.0) continue;
        const std::array<double, 3>& fi = f[k++];
        for (std::size_t c = 0; c < 3; ++c) {
          const double l = static_cast<double>(rgb[3 * i + c]);
          s.err[c] += (l - fi[c]) * (l - fi[c]) * omega[i];
          s.map[c] += l * l * omega[i];
        }
        s.omega += omega[i];
      }
    });
    for (const RadianceSums::Row& s : sums.rows) {
      for (std::size_t c = 0; c < 3; ++c) {
        sums.err[c] += s.err[c];
        sums.map[c] += s.map[c];
      }
      sums.omega += s.omega;
    }
  };
}

io::RadianceErrorRecord radiance_error(const RadianceSums& sums) {
  io::RadianceErrorRecord r;
  for (std::size_t c = 0; c < 3; ++c) {
    r.rms_error[c] = sums.omega > 0.0 ? std::sqrt(sums.err[c] / sums.omega) : 0.0;
    r.map_rms[c] = sums.omega > 0.0 ? std::sqrt(sums.map[c] / sums.omega) : 0.0;
    r.rms_relative[c] = r.map_rms[c] > 0.0 ? r.rms_error[c] / r.map_rms[c] : 0.0;
  }
  return r;
}

// The document's record of the map and the file; a note when the file was made from
// another map, a warning for negative texels.
void describe(VerifyResult& out, const MapInput& input, const ShFile& file, const MapPass& pass) {
  io::VerifyDocument& doc = out.document;
  const io::CoeffDocument& projected = pass.projected.document;
  doc.map = *projected.source;
  doc.projection = *projected.projection;
  doc.color_space = projected.color_space;
  doc.file.path = file.path;
  doc.file.sha256 = file.sha256;
  doc.file.format = file.format;
  doc.file.target = file.target;
  if (!file.target.empty()) doc.file.provenance = file.provenance;
  doc.file.kind = file.kind;
  doc.file.lmax = file.coeffs.lmax();
  doc.file.axes = Axes::parse(file.axes).to_string();
  doc.file.frame_rotation = file.frame_rotation;
  doc.file.window = file.window;
  doc.file.lights = static_cast<int>(file.lights.size());
  if (file.source) {
    doc.file.source_matches = file.source->sha256 == doc.map.sha256;
    if (!*doc.file.source_matches) {
      out.notes.push_back(file.path + " was made from another file than " + input.path +
                          " (sha256 differs); comparing anyway");
    }
  }
  if (pass.projected.texels.negative > 0) {
    out.warnings.push_back(pass.projected.negative_file + ": " + std::to_string(pass.projected.texels.negative) +
                           " negative texel values (policy " +
                           std::string(envmap::policy_name(input.texels.negative)) + ")");
  }
}

// E at the file-frame images of base-frame normals, in fixed parts.
std::vector<std::array<double, 3>> irradiance_at(const std::vector<Vec3>& normals, const FileFunction& fn,
                                                 const Mat3& frame, const Exec& exec) {
  std::vector<std::array<double, 3>> sh_e(normals.size());
  parallel_for(exec, (normals.size() + kNormalPart - 1) / kNormalPart, [&](std::size_t part) {
    CancelPoll poll(exec.cancel, 4 * kEvalPiece * static_cast<std::size_t>(fn.scratch_size()));
    const std::size_t end = std::min(normals.size(), (part + 1) * kNormalPart);
    std::vector<Vec3> framed;
    for (std::size_t k0 = part * kNormalPart; k0 < end; k0 += kEvalPiece) {
      const std::size_t n = std::min(kEvalPiece, end - k0);
      framed.clear();
      for (std::size_t k = k0; k < k0 + n; ++k) framed.push_back(frame * normals[k]);
      fn.irradiance(framed, std::span(sh_e).subspan(k0, n));
      poll.step();
    }
  });
  return sh_e;
}

// The irradiance comparison over the Fibonacci sphere (bake/verify.h) into `e`.
void compare_irradiance(io::IrradianceErrorRecord& e, int count, const FileFunction& fn, const Mat3& frame,
                        const envmap::IrradianceReference& reference, const Exec& exec) {
  const std::vector<Vec3> normals = fibonacci_sphere(count);
  std::vector<envmap::IrradianceEstimate> ref(normals.size());
  reference.evaluate(normals, ref, exec);
  const std::vector<std::array<double, 3>> sh_e = irradiance_at(normals, fn, frame, exec);
  e.normals = count;
  e.relative_floor = kRelativeFloor;
  for (const envmap::IrradianceEstimate& r : ref) {
    for (std::size_t c = 0; c < 3; ++c) e.peak[c] = std::max(e.peak[c], r.value[c]);
  }
  std::array<double, 3> rel_sum{};
  for (std::size_t k = 0; k < normals.size(); ++k) {
    for (std::size_t c = 0; c < 3; ++c) {
      const double floor = kRelativeFloor * e.peak[c];
      const double denom = std::max(ref[k].value[c], floor);
      if (ref[k].value[c] < floor) ++e.floored;
      const double diff = std::fabs(sh_e[k][c] - ref[k].value[c]);
      const double rel = denom > 0.0 ? diff / denom : diff;
      rel_sum[c] += rel;
      if (rel > e.max_relative[c] || k == 0) {
        e.max_relative[c] = rel;
        e.worst_direction[c] = frame * normals[k];
      }
      if (e.peak[c] > 0.0) e.max_over_peak[c] = std::max(e.max_over_peak[c], diff / e.peak[c]);
      if (denom > 0.0) e.reference_bound = std::max(e.reference_bound, ref[k].bound[c] / denom);
    }
  }
  for (std::size_t c = 0; c < 3; ++c) e.mean_relative[c] = rel_sum[c] / static_cast<double>(normals.size());
  e.reference_columns = reference.leaf_columns();
  e.reference_rows = reference.leaf_rows();
  e.reference_occupied = reference.occupied_leaves();
}

// |c - p| / |p| against the map's own projection p, in the file's quantity.
io::Rgb3 projection_difference(const ShFile& file, const sh::ShCoeffs& projected) {
  sh::ShCoeffs p = projected;
  if (!file.radiance()) {
    p = sh::irradiance_from_radiance(p);
    if (file.kind == io::kKindIrradianceOverPi) {
      for (double& v : p.data()) v /= kPi;
    }
  }
  return relative_difference(file.coeffs, p);
}

// A warning when the reference is too coarse for the error it measures.
void warn_of_coarse_reference(const io::IrradianceErrorRecord& e, std::vector<std::string>& warnings) {
  const double worst = std::max({e.max_relative[0], e.max_relative[1], e.max_relative[2]});
  if (e.reference_bound > 0.1 * worst && e.reference_bound > 1e-12) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "the brute-force reference is only known to %.2g relative, not far below the measured error "
                  "%.2g; raise --reference-level for a sharper figure",
                  e.reference_bound, worst);
    warnings.push_back(buf);
  }
}

}  // namespace

VerifyResult verify_map(const MapInput& input, const std::string& sh_path, const VerifyOptions& options) {
  if (options.normals < 1) {
    throw Error(ErrorKind::invalid_argument, "--normals must be at least 1, not " + std::to_string(options.normals));
  }
  const ShFile file = read_sh_file(sh_path, options.file, options.exec.cancel);
  const FileFunction fn(file);
  const Mat3 frame = file.frame();
  const bool radiance = file.radiance();

  RadianceSums sums;
  MapPass pass = read_map_in_frame(input, file.coeffs.lmax(), &file, options.max_level, options.exec,
                                   radiance ? radiance_observer(fn, options.exec, sums) : TexelObserver());

  VerifyResult out;
  out.warnings = pass.projected.warnings;
  out.notes = pass.projected.notes;
  out.notes.insert(out.notes.end(), file.assumptions.begin(), file.assumptions.end());
  describe(out, input, file, pass);
  io::VerifyDocument& doc = out.document;
  if (radiance) doc.radiance = radiance_error(sums);
  compare_irradiance(doc.irradiance, options.normals, fn, frame, pass.reference, options.exec);

  if (fn.radiance()) doc.radiance_minimum = minimum_of(*fn.radiance(), options.exec);
  doc.irradiance_minimum = minimum_of(fn.irradiance_coeffs(), options.exec);
  if (file.coeffs.lmax() > sh::kMaxMinimumLmax) {
    out.notes.push_back("the minimum over the sphere is searched for lmax <= " +
                        std::to_string(sh::kMaxMinimumLmax) + "; not reported");
  }
  doc.projection_difference = projection_difference(file, pass.projected.document.coeffs);
  warn_of_coarse_reference(doc.irradiance, out.warnings);
  return out;
}

}  // namespace shbake::bake
