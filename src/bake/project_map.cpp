// SPDX-License-Identifier: MIT
#include "bake/project_map.h"

#include <bit>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <future>
#include <memory>

#include "bake/rotate_coeffs.h"
#include "bake/strip_queue.h"
#include "envmap/quality_projection.h"
#include "core/error.h"
#include "io/color.h"
#include "io/files.h"

namespace shbake::bake {
namespace {

// Which texel policies can have anything to do in a strip, from one branch-free pass over
// the bits (vectorised; the policies' own loops branch per value): a value is non-finite
// when its exponent bits are all ones, and can be negative only when its sign bit is set.
struct StripBits {
  bool nonfinite = false;
  bool sign = false;
};

StripBits scan_bits(std::span<const float> rgb) noexcept {
  std::uint32_t nonfinite = 0, sign = 0;
  for (const float v : rgb) {
    const auto b = std::bit_cast<std::uint32_t>(v);
    nonfinite |= static_cast<std::uint32_t>((b & 0x7f800000u) == 0x7f800000u);
    sign |= b >> 31;
  }
  return {nonfinite != 0, sign != 0};
}

// File values -> working-space values for one strip: the non-finite policy on the file's
// values (so counts and coordinates are the file's), the colour conversion, then the
// negative policy on working-space values (what is integrated). Returns false, converting
// nothing, once a non-finite value waits for an error. A policy is skipped when the scan
// shows it would neither count nor change anything, which leaves every value as it is.
// The strip's layout changes neither values nor the report.
bool condition_strip(std::span<float> rgb, RgbLayout layout, int width, int y0,
                     const MapInput& input, const io::ColorConversion& colour, const Exec& exec,
                     ProjectedMap& out, std::int64_t& saturated) {
  const StripBits bits = scan_bits(rgb);
  if (bits.nonfinite) {
    envmap::apply_nonfinite_policy(rgb, width, y0, input.texels, out.texels, layout);
    if (input.texels.nonfinite == envmap::NonFinitePolicy::error && out.texels.nonfinite() > 0) {
      return false;
    }
  }
  saturated += colour.apply(rgb, width, layout, exec);
  // Unchanged values with clear sign bits stay non-negative; anything else is checked.
  if (bits.sign || bits.nonfinite || colour.kind() != io::ColorConversion::Kind::none) {
    envmap::apply_negative_policy(rgb, width, y0, input.texels, out.texels, layout);
  }
  return true;
}

std::string matrix_text(const Mat3& m) {
  std::string s = "matrix:";
  char buf[32];
  for (int k = 0; k < 9; ++k) {
    std::snprintf(buf, sizeof buf, "%.17g", m(k / 3, k % 3));
    s += (k ? "," : "") + std::string(buf);
  }
  return s;
}

}  // namespace

std::vector<std::string> input_files(const MapInput& input) {
  if (input.face_paths.size() == 6) return input.face_paths;
  if (!input.face_paths.empty()) {
    throw Error(ErrorKind::invalid_argument,
                "give one input image, or six face images for --layout faces");
  }
  if (input.layout == LayoutChoice::automatic || input.layout == LayoutChoice::faces) {
    std::vector<std::string> faces = expand_face_pattern(input.path);
    if (!faces.empty()) return faces;
  }
  if (input.layout == LayoutChoice::faces) {
    throw Error(ErrorKind::invalid_argument,
                input.path + ": --layout faces needs six face files or a pattern holding "
                             "{face} (replaced by px, nx, py, ny, pz, nz)");
  }
  return {input.path};
}

namespace {

// The files of a map with their readers, the chosen layout and each file's colour
// conversion: everything decided before the first pixel is read.
struct OpenedMap {
  std::vector<std::string> files;
  std::vector<std::unique_ptr<io::ImageReader>> readers;
  ChosenLayout chosen;
  std::vector<io::ColorConversion> colours;
};

OpenedMap open_map(const MapInput& input, const CancelToken& cancel, std::vector<std::string>& warnings,
                   std::vector<std::string>& notes) {
  const io::ColorContext colour_context(input.color);
  OpenedMap m;
  m.files = input_files(input);
  io::ReadOptions read = input.read;
  read.cancel = cancel;
  // Every header is read and checked before any pixel.
  for (const std::string& f : m.files) {
    m.readers.push_back(std::make_unique<io::ImageReader>(f, read));
    for (const auto& w : m.readers.back()->header().warnings) warnings.push_back(f + ": " + w);
    for (const auto& n : m.readers.back()->header().notes) notes.push_back(f + ": " + n);
  }
  const io::ImageHeader& h = m.readers.front()->header();
  const LayoutRequest request{input.layout, input.cube_convention, m.files.size() == 6};
  m.chosen = choose_layout(m.files.front(), request, h, warnings);
  for (std::size_t k = 1; k < m.readers.size(); ++k) {
    const io::ImageHeader& hk = m.readers[k]->header();
    if (hk.width != h.width || hk.height != h.height) {
      throw Error(ErrorKind::invalid_input,
                  m.files[k] + ": reading header: face is " + std::to_string(hk.width) + "x" +
                      std::to_string(hk.height) + ", expected " + std::to_string(h.width) +
                      "x" + std::to_string(h.height) + " like " + m.files.front());
    }
  }
  notes.push_back((m.files.size() == 6 ? input.path : m.files.front()) + ": layout " +
                  std::string(m.chosen.layout->name()) + " (" + m.chosen.reason + ")");
  // Each file's own metadata decides its input colour space (face files may differ).
  for (std::size_t k = 0; k < m.readers.size(); ++k) {
    m.colours.push_back(
        colour_context.conversion(io::file_color(m.readers[k]->header()), m.files[k]));
    if (!m.colours.back().note().empty()) notes.push_back(m.files[k] + ": " + m.colours.back().note());
  }
  return m;
}

// Reads every strip of every file (decoding overlapped with the work on the previous strip
// when exec allows a second thread, bake/strip_queue.h), in the texel layout `texels`,
// conditions it and hands the clean ones to visit(layout row, rows, rgb); six face files
// are the rows of one virtual strip.
// Every strip is conditioned and visited on the calling thread in ascending order, so
// results do not depend on the overlap. After the last strip, throws for non-finite texels
// under NonFinitePolicy::error. Returns the number of values the colour conversion
// saturated.
std::int64_t stream_map(OpenedMap& m, const MapInput& input, const Exec& exec, RgbLayout texels,
                        ProjectedMap& out,
                        const std::function<void(int, int, std::span<const float>)>& visit) {
  std::vector<io::ImageReader*> readers;
  std::vector<int> row0;  // first layout row of each file
  int rows_before = 0;
  for (const auto& r : m.readers) {
    readers.push_back(r.get());
    row0.push_back(rows_before);
    rows_before += r->header().height;
  }
  StripQueueOptions queue_options;
  queue_options.background = resolve_threads(exec) > 1;
  queue_options.layout = texels;
  StripQueue queue(readers, queue_options);
  bool poisoned = false;  // a non-finite value is pending an error: stop passing strips on
  std::int64_t saturated = 0;  // values the colour conversion took beyond the float range
  std::size_t bad_file = 0;
  while (const std::optional<StripQueue::Strip> s = queue.next()) {
    exec.cancel.check();
    const int width = readers[s->file]->header().width;
    const std::int64_t negative_before = out.texels.negative;
    if (!poisoned &&
        !condition_strip(s->rgb, s->layout, width, s->y0, input, m.colours[s->file], exec, out,
                         saturated)) {
      poisoned = true;
      bad_file = s->file;
    }
    if (negative_before == 0 && out.texels.negative > 0) out.negative_file = m.files[s->file];
    if (!poisoned) visit(row0[s->file] + s->y0, s->rows, s->rgb);
  }
  if (poisoned) {
    const auto& t = out.texels;
    throw Error(ErrorKind::invalid_input,
                m.files[bad_file] + ": checking texels: " + std::to_string(t.nan) + " NaN and " +
                    std::to_string(t.inf) + " infinite values, the first at pixel (" +
                    std::to_string(t.first_nonfinite.x) + ", " +
                    std::to_string(t.first_nonfinite.y) +
                    "); expected finite radiance (use --nonfinite zero|clamp to repair)");
  }
  return saturated;
}

// The source record of the map: its files (a cube's faces with their own digests), size,
// layout and channels.
io::SourceRecord source_record(const std::vector<std::string>& files, const std::vector<std::string>& sha256,
                               const io::ImageHeader& h, const ChosenLayout& chosen) {
  io::SourceRecord src;
  src.path = files.front();
  src.sha256 = sha256.front();
  src.width = h.width;
  src.height = h.height;
  src.subimage = h.subimage;
  src.layout = std::string(chosen.layout->name());
  src.layout_source = chosen.source;
  src.cube_convention = chosen.cube_convention;
  src.channels = h.channel_mapping;
  src.channel_model = h.channel_model;
  src.integer_divisor = h.integer_divisor;
  src.value_divisor = h.value_divisor;
  src.orientation = h.orientation;
  if (files.size() == 6) {
    for (std::size_t k = 0; k < files.size(); ++k) src.faces.push_back({files[k], sha256[k]});
  }
  return src;
}

io::ProjectionRecord projection_record(const envmap::QualityIntegrator& integrator, const ProjectedMap& out,
                                       const MapInput& input) {
  io::ProjectionRecord pr;
  const envmap::ProjectionSummary plan = integrator.summary();
  pr.method = std::string(envmap::projection_method_name(plan.method));
  pr.quality = std::string(envmap::quality_name(plan.quality));
  pr.grid = plan.reduced ? "latlong" : "source";
  pr.grid_width = plan.grid_width;
  pr.grid_height = plan.grid_height;
  pr.max_resolution = plan.max_resolution;
  pr.exact_lmax = plan.exact_lmax;
  pr.texels = integrator.texel_count();
  pr.solid_angle_sum = integrator.solid_angle_sum();
  pr.negative_values = out.texels.negative;
  pr.negative_policy = std::string(envmap::policy_name(input.texels.negative));
  pr.nonfinite_values = out.texels.nonfinite();
  pr.nonfinite_policy = std::string(envmap::policy_name(input.texels.nonfinite));
  return pr;
}

}  // namespace

void scan_map(const MapInput& input, const StripObserver& observer, const Exec& exec) {
  ProjectedMap scratch;
  OpenedMap m = open_map(input, exec.cancel, scratch.warnings, scratch.notes);
  stream_map(m, input, exec, RgbLayout::interleaved, scratch,
             [&](int y0, int rows, std::span<const float> rgb) {
               observer(*m.chosen.layout, y0, rows, rgb);
             });
}

ProjectedMap project_map(const MapInput& input, const envmap::ProjectOptions& base_options,
                         std::span<const RotationSpec> rotations, const StripObserver& observer,
                         const PipelineOptions& pipeline) {
  envmap::ProjectOptions options = base_options;
  for (const RotationSpec& r : rotations) options.rotation = r.matrix * options.rotation;
  ProjectedMap out;
  OpenedMap m = open_map(input, options.exec.cancel, out.warnings, out.notes);
  const std::vector<std::string>& files = m.files;
  const io::ImageHeader& h = m.readers.front()->header();
  const ChosenLayout& chosen = m.chosen;
  // The method (resolve_projection_method, with its errors) and the quality's grid
  // (envmap/quality_projection.h): reference is make_integrator's integrator unchanged.
  const auto integrator = std::make_unique<envmap::QualityIntegrator>(pipeline.method, *chosen.layout,
                                                              options, input.quality, files.front());
  // The SHA-256 of every file only reads the files: with threads to spare it runs beside
  // the decoding and projection instead of after them.
  std::future<std::vector<std::string>> hashes = std::async(
      resolve_threads(options.exec) > 1 ? std::launch::async : std::launch::deferred,
      [&files, cancel = options.exec.cancel] {
        std::vector<std::string> digests;
        for (const std::string& f : files) digests.push_back(io::sha256_file(f, cancel));
        return digests;
      });
  // Strips in the layout the integrator reads fastest; an observer sees interleaved ones.
  const RgbLayout texels = observer ? RgbLayout::interleaved : integrator->strip_layout();
  const std::int64_t saturated = stream_map(
      m, input, options.exec, texels, out, [&](int y0, int rows, std::span<const float> rgb) {
        if (observer) observer(*chosen.layout, y0, rows, rgb);
        if (pipeline.any_layout_observer) pipeline.any_layout_observer(*chosen.layout, y0, rows, rgb, texels);
        integrator->add_rows({y0, rows, rgb, texels});
      });

  io::CoeffDocument& doc = out.document;
  doc.kind = "radiance";
  doc.channels = {"R", "G", "B"};
  doc.coeffs = integrator->result();
  options.exec.cancel.check();
  doc.axes = options.axes.to_string();
  if (!(base_options.rotation == Mat3::identity())) {
    record_frame_rotation(doc, {matrix_text(base_options.rotation), base_options.rotation,
                                "project", integrator->rotation_method()});
  }
  for (const RotationSpec& r : rotations) {
    record_frame_rotation(doc, {r.text, r.matrix, "project", integrator->rotation_method()});
  }
  doc.color_space = m.colours.front().record();
  if (saturated > 0) {
    out.warnings.push_back(input.path + ": the colour conversion " + doc.color_space.input +
                           " -> " + doc.color_space.working + " took " +
                           std::to_string(saturated) +
                           " values beyond the float range; they were saturated to +-FLT_MAX");
  }
  doc.source = source_record(files, hashes.get(), h, chosen);
  doc.projection = projection_record(*integrator, out, input);
  return out;
}

}  // namespace shbake::bake
