// SPDX-License-Identifier: MIT
#include "bake/irradiance.h"

#include <cmath>
#include <filesystem>
#include <optional>
#include <string>

#include "core/constants.h"
#include "core/error.h"
#include "core/version.h"
#include "io/files.h"
#include "io/json_limits.h"
#include "io/target_json.h"
#include "sh/basis.h"
#include "sh/irradiance.h"
#include "sh/nonneg_fit.h"
#include "sh/sphere_min.h"

namespace shbake::bake {
namespace {

/// The input named in errors about the outputs.
std::string source_of(const IrradianceBake& bake) {
  if (bake.document.input) return io::portable_path(bake.document.input->path);
  if (bake.document.source) return io::portable_path(bake.document.source->path);
  return "a coefficient file";
}

/// Rethrows e; an invalid-input error (of a stage that does not know the file) with the
/// input `name` in front.
[[noreturn]] void rethrow_named(const Error& e, const std::string& name) {
  if (e.kind() != ErrorKind::invalid_input) throw e;
  throw Error(e.kind(), name + ": " + e.what());
}

std::vector<double> minima(const sh::ShCoeffs& f, const Exec& exec) {
  std::vector<double> out;
  if (f.lmax() > sh::kMaxMinimumLmax) return out;
  for (const auto& m : sh::sphere_minimum(f, exec)) out.push_back(m.value);
  return out;
}

sh::ShCoeffs truncate(const sh::ShCoeffs& c, int lmax) {
  sh::ShCoeffs out(lmax, c.channels());
  for (int i = 0; i < out.size(); ++i) {
    for (int ch = 0; ch < c.channels(); ++ch) out(i, ch) = c(i, ch);
  }
  return out;
}

void fill_from_map(const ProjectedMap& map, IrradianceBake& out) {
  out.texels = map.texels;
  out.warnings = map.warnings;
  out.notes = map.notes;
  io::IrradianceDocument& doc = out.document;
  doc.channels = map.document.channels;
  doc.axes = map.document.axes;
  doc.frame_rotation = map.document.frame_rotation;
  doc.rotations = map.document.rotations;
  doc.color_space = map.document.color_space;
  doc.source = map.document.source;
  doc.projection = map.document.projection;
}

void add_blocks(const IrradianceOptions& options, std::optional<BlockSums>& blocks, const envmap::Layout& layout,
                int y0, int rows, std::span<const float> rgb, RgbLayout texels = RgbLayout::interleaved) {
  if (!options.check) return;
  if (!blocks) blocks.emplace(layout, options.check->max_blocks, options.check->luminance_weights);
  blocks->add_rows(layout, y0, rows, rgb, texels);
}

void record_check(const IrradianceOptions& options, const std::optional<BlockSums>& blocks, IrradianceBake& out) {
  if (!options.check || !blocks) return;
  io::IrradianceDocument& doc = out.document;
  doc.error_estimate = check_irradiance(*blocks, sh::irradiance_from_radiance(out.radiance), doc.lights,
                                        options.axes, doc.window.min_after, *options.check, options.exec);
}

}  // namespace

IrradianceBake irradiance_with_sun(const MapInput& input, const IrradianceOptions& options,
                                   const envmap::ProjectOptions& project) {
  const envmap::SunOptions& sun = *options.sun;
  envmap::LuminanceStats stats(sun.luminance_weights);
  std::optional<BlockSums> blocks;
  ProjectedMap map = project_map(input, project, {}, [&](const envmap::Layout& layout, int y0, int rows,
                                                      std::span<const float> rgb) {
    stats.add_rows(layout, y0, rows, rgb);
    add_blocks(options, blocks, layout, y0, rows, rgb);
  });
  const double median = stats.median();
  const double threshold = sun.threshold_ratio * median;
  std::optional<envmap::SunFinder> finder;
  scan_map(input, [&](const envmap::Layout& layout, int y0, int rows, std::span<const float> rgb) {
    if (!finder) finder.emplace(layout, sun, threshold, stats.total_flux());
    finder->add_rows(y0, rows, rgb);
  }, project.exec);
  envmap::SunSearch found = finder ? finder->finish() : envmap::SunSearch{};

  // Subtract the sources' texels from the projection exactly as the projector added them.
  sh::ShCoeffs& radiance = map.document.coeffs;
  const sh::Basis basis(radiance.lmax());
  std::vector<double> y(static_cast<std::size_t>(basis.size()));
  IrradianceBake out;
  fill_from_map(map, out);
  // A texel is 4 n multiply-adds; a sun of many texels at a high lmax is seconds of work.
  CancelPoll poll(project.exec.cancel, 4 * y.size());
  for (const envmap::SunLight& light : found.lights) {
    for (const envmap::SunTexel& t : light.texels) {
      poll.step();
      basis.eval(options.axes.apply(t.dir), y);
      for (int c = 0; c < 3; ++c) {
        const double r = t.omega * static_cast<double>(t.rgb[static_cast<std::size_t>(c)]);
        for (int i = 0; i < radiance.size(); ++i) radiance(i, c) -= r * y[static_cast<std::size_t>(i)];
      }
    }
    io::LightRecord rec;
    rec.direction = options.axes.apply(light.direction);
    rec.solid_angle = light.solid_angle;
    rec.angular_radius = 2.0 * std::asin(std::sqrt(light.solid_angle / kFourPi));
    rec.radiance = light.radiance;
    rec.irradiance = light.irradiance;
    rec.texels = static_cast<std::int64_t>(light.texels.size());
    rec.flux_fraction = light.flux_fraction;
    out.document.lights.push_back(rec);
  }
  io::SunExtractionRecord record;
  record.threshold_ratio = sun.threshold_ratio;
  record.min_flux_fraction = sun.min_flux_fraction;
  record.max_solid_angle_fraction = sun.max_solid_angle_fraction;
  record.luminance_weights = sun.luminance_weights;
  record.median_luminance = median;
  record.threshold = threshold;
  record.total_flux = stats.total_flux();
  record.candidate_texels = found.candidate_texels;
  record.components = found.components;
  out.document.sun_extraction = record;
  out.radiance = finish_irradiance(radiance, options, out.document);
  record_check(options, blocks, out);
  return out;
}

namespace {

/// The band weights of a window (not nonnegative_fit) for the irradiance e, with the
/// window's parameters recorded in w.
std::vector<double> band_weights(const sh::ShCoeffs& e, const IrradianceOptions& options, io::WindowRecord& w) {
  const int lmax = e.lmax();
  const sh::WindowSpec& spec = options.window;
  switch (spec.kind) {
    case sh::WindowKind::none:
      return sh::window_weights(spec, lmax);
    case sh::WindowKind::hann:
    case sh::WindowKind::lanczos:
    case sh::WindowKind::sinc4:
      w.width = sh::resolved_width(spec, lmax);
      w.applied = true;
      return sh::window_weights(spec, lmax);
    case sh::WindowKind::gaussian:
      w.strength = sh::resolved_strength(spec, lmax);
      w.applied = true;
      return sh::window_weights(spec, lmax);
    case sh::WindowKind::nonnegative: {
      const sh::NonNegativeWindow nn = sh::nonnegative_window(e, options.exec);
      w.family = "sinc4";
      w.applied = nn.needed;
      if (nn.needed) w.width = 1.0 / nn.s;
      return nn.weights;
    }
    case sh::WindowKind::nonnegative_fit:
      break;
  }
  throw Error(ErrorKind::internal, "band_weights: the non-negative fit has no band weights");
}

/// The non-negative fit of e (irradiance bands only: sh/nonneg_fit.h) in place, recorded in
/// w; returns the radiance whose irradiance it is: L'_lm = E'_lm / (scale A_l) where A_l != 0,
/// the map's L_lm in the odd bands l >= 3 (A_l = 0: the irradiance does not see them).
sh::ShCoeffs apply_fit(sh::ShCoeffs& e, const sh::ShCoeffs& radiance, double scale, const Exec& exec,
                       io::WindowRecord& w) {
  sh::NonNegativeFitOptions fit_options;
  fit_options.bands = sh::FitBands::irradiance;
  const sh::NonNegativeFit fit = sh::nonnegative_fit(e, fit_options, exec);
  w.applied = fit.needed;
  w.rms_change = fit.rms_change;
  w.min_after = fit.min_after;
  e = fit.coeffs;
  const std::vector<double> a = sh::lambert_coefficients(e.lmax());
  sh::ShCoeffs out = radiance;
  for (int l = 0; l <= e.lmax(); ++l) {
    const double al = a[static_cast<std::size_t>(l)];
    if (al == 0.0) continue;
    for (int i = sh::sh_index(l, -l); i <= sh::sh_index(l, l); ++i) {
      for (int ch = 0; ch < e.channels(); ++ch) out(i, ch) = e(i, ch) / (scale * al);
    }
  }
  return out;
}

sh::ShCoeffs finish_unscaled(const sh::ShCoeffs& radiance, const IrradianceOptions& options,
                             io::IrradianceDocument& doc) {
  const int lmax = radiance.lmax();
  const double scale = options.divide_by_pi ? 1.0 / kPi : 1.0;
  sh::ShCoeffs e = sh::irradiance_from_radiance(radiance);
  if (options.divide_by_pi) {
    for (double& v : e.data()) v *= scale;
  }

  io::WindowRecord& w = doc.window;
  w.name = std::string(sh::window_name(options.window.kind));
  w.min_before = minima(e, options.exec);
  sh::ShCoeffs windowed_radiance = radiance;
  if (options.window.kind == sh::WindowKind::nonnegative_fit) {
    windowed_radiance = apply_fit(e, radiance, scale, options.exec, w);
  } else {
    const std::vector<double> h = band_weights(e, options, w);
    w.weights = h;
    w.rms_change = sh::window_rms_change(e, h);
    sh::scale_bands(windowed_radiance, h);
    sh::scale_bands(e, h);
    w.min_after = w.applied ? minima(e, options.exec) : w.min_before;
  }

  doc.kind = options.divide_by_pi ? io::kKindIrradianceOverPi : io::kKindIrradiance;
  doc.coeffs = e;
  doc.matrices.clear();
  if (lmax >= 2) {
    for (int ch = 0; ch < e.channels(); ++ch) {
      doc.matrices.push_back(sh::irradiance_matrix(windowed_radiance, ch, scale));
    }
  }
  return windowed_radiance;
}

// Every value finish_unscaled computes is positively homogeneous of degree 1 in the radiance
// (coefficients, matrices, minima, RMS changes; the window weights do not change with
// scale; the non-negative fit scales with a power of two exactly, sh/nonneg_fit.h), and no intermediate exceeds 2^30 times the largest coefficient (A_l <= pi, point
// values of up to (lmax + 1)^2 terms of |Y| <= 15). So coefficients up to 2^900 are
// computed as they are and larger ones scaled down by a power of two and back (exact).
constexpr double kUnscaledLimit = 0x1p900;

/// v * 2^e; throws Error(invalid_input) naming `what` if that exceeds the double range.
double scaled_back(double v, int e, const std::string& what) {
  const double out = std::ldexp(v, e);
  if (!std::isfinite(out)) {
    throw Error(ErrorKind::invalid_input,
                what + " exceeds the double range (1.8e308); scale the input down");
  }
  return out;
}

void scale_back(std::vector<double>& v, int e, const std::string& what) {
  for (double& x : v) x = scaled_back(x, e, what);
}

}  // namespace

sh::ShCoeffs finish_irradiance(const sh::ShCoeffs& radiance, const IrradianceOptions& options,
                               io::IrradianceDocument& doc) {
  const int e = sh::overflow_exponent(radiance.data(), kUnscaledLimit);
  if (e == 0) return finish_unscaled(radiance, options, doc);
  sh::ShCoeffs scaled = radiance;
  sh::scale_by_power_of_two(scaled.data(), -e);
  sh::ShCoeffs windowed = finish_unscaled(scaled, options, doc);
  sh::scale_by_power_of_two(windowed.data(), e);  // at most the input's magnitude
  for (int i = 0; i < doc.coeffs.size(); ++i) {
    for (int ch = 0; ch < doc.coeffs.channels(); ++ch) {
      doc.coeffs(i, ch) = scaled_back(doc.coeffs(i, ch), e,
                                      "irradiance: E_lm = A_l L_lm of coefficient " + std::to_string(i) +
                                          ", channel " + std::to_string(ch));
    }
  }
  for (sh::Mat4& m : doc.matrices) {
    for (auto& row : m) {
      for (double& x : row) x = scaled_back(x, e, "irradiance: an entry of the matrix M");
    }
  }
  scale_back(doc.window.min_before, e, "irradiance: the minimum over the sphere");
  scale_back(doc.window.min_after, e, "irradiance: the minimum over the sphere after the window");
  scale_back(doc.window.rms_change, e, "irradiance: the RMS change of the window");
  return windowed;
}

IrradianceBake irradiance_from_map(const MapInput& input, const IrradianceOptions& options) {
  envmap::ProjectOptions project;
  project.lmax = options.lmax;
  project.axes = options.axes;
  project.exec = options.exec;
  if (options.sun) return irradiance_with_sun(input, options, project);
  std::optional<BlockSums> blocks;
  PipelineOptions pipeline;
  if (options.check) {
    pipeline.any_layout_observer = [&](const envmap::Layout& layout, int y0, int rows, std::span<const float> rgb,
                                       RgbLayout texels) { add_blocks(options, blocks, layout, y0, rows, rgb, texels); };
  }
  ProjectedMap map = project_map(input, project, {}, {}, pipeline);
  IrradianceBake out;
  fill_from_map(map, out);
  out.radiance = finish_irradiance(map.document.coeffs, options, out.document);
  record_check(options, blocks, out);
  return out;
}

IrradianceBake irradiance_from_projection(const ProjectedMap& map, const IrradianceOptions& options) {
  if (map.document.coeffs.lmax() < options.lmax) {
    throw Error(ErrorKind::internal, "irradiance_from_projection: the projection has lmax " +
                                         std::to_string(map.document.coeffs.lmax()) + " < " +
                                         std::to_string(options.lmax));
  }
  IrradianceBake out;
  fill_from_map(map, out);
  out.radiance = finish_irradiance(truncate(map.document.coeffs, options.lmax), options, out.document);
  return out;
}

IrradianceBake irradiance_from_coeff_file(const std::string& path, const IrradianceOptions& options) {
  if (options.sun) {
    throw Error(ErrorKind::invalid_argument,
                path + ": --extract-sun needs the map's texels; give the environment map, not a "
                       "coefficient file");
  }
  if (!options.axes.is_identity()) {
    throw Error(ErrorKind::invalid_argument,
                path + ": --axes applies when projecting a map; a coefficient file keeps the frame "
                       "it was projected in");
  }
  const std::string text = io::read_json_file({path, "reading SH coefficients"}, options.exec.cancel);
  const io::CoeffDocument radiance = io::parse_coeff_json(text, path, options.exec.cancel);
  if (radiance.kind != "radiance") {
    throw Error(ErrorKind::invalid_input, path + ": reading SH coefficients: kind is '" +
                                              radiance.kind + "', expected radiance");
  }
  if (radiance.coeffs.lmax() < options.lmax) {
    throw Error(ErrorKind::invalid_input,
                path + ": reading SH coefficients: the file has lmax " +
                    std::to_string(radiance.coeffs.lmax()) + ", lower than the requested --lmax " +
                    std::to_string(options.lmax));
  }
  IrradianceBake out;
  io::IrradianceDocument& doc = out.document;
  doc.channels = radiance.channels;
  doc.axes = radiance.axes;
  doc.frame_rotation = radiance.frame_rotation;
  doc.rotations = radiance.rotations;
  doc.color_space = radiance.color_space;
  io::InputRecord in;
  in.path = path;
  in.sha256 = io::sha256_file(path, options.exec.cancel);
  in.format = io::kCoeffFormat;
  in.kind = radiance.kind;
  doc.input = in;
  try {
    out.radiance = finish_irradiance(truncate(radiance.coeffs, options.lmax), options, doc);
  } catch (const Error& e) {
    rethrow_named(e, path);
  }
  return out;
}

std::string target_label(const io::IrradianceDocument& doc) {
  if (doc.input) return std::filesystem::path(doc.input->path).stem().string();
  if (doc.source) return std::filesystem::path(doc.source->path).stem().string();
  return "environment";
}

void check_request(const IrradianceOptions& options, const TargetRequest& request, bool shader) {
  const targets::TargetInfo& info = targets::target_info(request.target);
  if (options.window.kind == sh::WindowKind::nonnegative_fit && options.lmax > sh::kMaxNonNegativeFitLmax) {
    throw Error(ErrorKind::unsupported, "--window nonnegative-fit: the non-negative fit solves for up to lmax " +
                                            std::to_string(sh::kMaxNonNegativeFitLmax) + " (" +
                                            std::to_string((sh::kMaxNonNegativeFitLmax + 1) * (sh::kMaxNonNegativeFitLmax + 1)) +
                                            " coefficients a channel), not --lmax " + std::to_string(options.lmax) +
                                            "; use --window nonnegative above it");
  }
  const bool keeps_frame = request.target == targets::Target::native ||
                           request.target == targets::Target::directx;
  if (!keeps_frame && !options.axes.is_identity()) {
    throw Error(ErrorKind::invalid_argument,
                "--axes and --target " + std::string(info.name) +
                    " both choose the frame; use --target-axes to change the engine frame");
  }
  if (request.target == targets::Target::native && request.axes) {
    throw Error(ErrorKind::invalid_argument,
                "--target-axes applies to engine targets; use --axes for the native frame");
  }
  if (request.target != targets::Target::native) {
    if (options.lmax > info.max_lmax) {
      throw Error(ErrorKind::invalid_argument, "--target " + std::string(info.name) + " holds lmax <= " +
                                                   std::to_string(info.max_lmax) + ", not " +
                                                   std::to_string(options.lmax));
    }
    if (request.target == targets::Target::directx && options.lmax < 1) {
      throw Error(ErrorKind::invalid_argument,
                  "--target directx: DirectXMath SH orders are 2..6 bands, i.e. lmax 1..5");
    }
    if (options.divide_by_pi && !info.honours_divide_by_pi) {
      throw Error(ErrorKind::invalid_argument, "--divide-by-pi: the " + std::string(info.name) +
                                                   " target's quantity is fixed (" + std::string(info.quantity) + ")");
    }
  }
  if (shader && options.lmax > 2) {
    throw Error(ErrorKind::invalid_argument,
                "--shader: snippets hold the l <= 2 irradiance (9 coefficients); use --lmax 2 or less");
  }
}

targets::EngineData engine_data(const IrradianceBake& bake, const IrradianceOptions& options,
                                const TargetRequest& request) {
  const targets::TargetInfo& info = targets::target_info(request.target);
  check_request(options, request, false);
  if (bake.radiance.channels() != 3) {
    throw Error(ErrorKind::invalid_input,
                "--target " + std::string(info.name) + ": engine formats and shader snippets hold R, G, B; the input has " +
                    std::to_string(bake.radiance.channels()) + " channel(s)");
  }
  targets::TargetInput in;
  in.radiance = bake.radiance;
  in.axes = bake.document.axes;
  in.divide_by_pi = options.divide_by_pi;
  in.lights = bake.document.lights;
  return targets::convert(request.target, in, request.axes);
}

std::string output_text(const IrradianceBake& bake, const IrradianceOptions& options,
                        const TargetRequest& request) {
  if (request.target == targets::Target::native) {
    check_request(options, request, false);
    return io::format_irradiance_json(bake.document, options.exec.cancel);
  }
  try {
    return io::format_target(engine_data(bake, options, request), bake.document, target_label(bake.document));
  } catch (const Error& e) {
    rethrow_named(e, source_of(bake));
  }
}

std::string shader_text(const IrradianceBake& bake, const IrradianceOptions& options,
                        const TargetRequest& request, io::ShaderLanguage language) {
  const targets::EngineData data = engine_data(bake, options, request);
  const targets::TargetInfo& info = targets::target_info(request.target);
  std::string description = "shbake " + std::string(kToolVersion) + " irradiance of " + source_of(bake) + "\n";
  description += "target " + std::string(info.name) + ": evaluates " +
                 (data.scale == 1.0 ? std::string("E(n), irradiance") : std::string("E(n)/pi, Lambertian radiance for albedo 1")) + "\n";
  description += "frame: " + std::string(info.frame) + "; from shbake's frame by --axes " + data.frame_axes + "\n";
  description += "window " + bake.document.window.name + ", " + std::to_string(bake.document.lights.size()) +
                 " analytic light(s)";
  try {
    return io::format_shader(targets::shader_data(data), language, description);
  } catch (const Error& e) {
    rethrow_named(e, source_of(bake));
  }
}

}  // namespace shbake::bake
