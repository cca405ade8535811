// SPDX-License-Identifier: MIT
// shbake brdf: material -> paraboloid (or isotropic) SH coefficient texture + JSON sidecar.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "bake/brdf_texture.h"
#include "brdf/model_table.h"
#include "cli/choice.h"
#include "cli/command.h"
#include "cli/map_options.h"
#include "cli/output_options.h"
#include "cli/ranges.h"
#include "cli/run_command.h"
#include "core/constants.h"
#include "core/error.h"

namespace shbake::cli {
namespace {

struct BrdfArgs {
  bake::MaterialSpec material;
  bake::BrdfTextureJob job;
  int lmax = -1;  // -1: choose from --max-error
};

// A parameter's option: "--" and its name, '_' as '-' ("--merl-lookup").
std::string parameter_flag(brdf::Parameter p) {
  std::string flag = "--" + std::string(brdf::parameter_info(p).name);
  std::replace(flag.begin(), flag.end(), '_', '-');
  return flag;
}

// The number a parameter's option sets (numeric parameters only).
double parameter_value(const bake::MaterialSpec& m, brdf::Parameter p) {
  using brdf::Parameter;
  switch (p) {
    case Parameter::albedo: return m.albedo;
    case Parameter::exponent: return m.exponent;
    case Parameter::alpha: return m.alpha;
    case Parameter::roughness: return m.roughness.value_or(1.0);
    case Parameter::f0: return m.f0;
    case Parameter::sigma: return m.sigma;
    case Parameter::merl:
    case Parameter::merl_lookup: break;
  }
  throw Error(ErrorKind::internal, "parameter_value: not a number");
}

// The material options given must be those of the model, within their ranges
// (brdf/model_table.h); the messages name the options.
void check_material_options(const CLI::App& app, const BrdfArgs& args) {
  std::vector<brdf::Parameter> given;
  for (const brdf::ParameterInfo& p : brdf::parameters()) {
    if (app.count(parameter_flag(p.parameter)) > 0) given.push_back(p.parameter);
  }
  if (const auto problem = brdf::parameter_problem(args.material.model, given, {parameter_flag, "--model"})) {
    throw Error(ErrorKind::invalid_argument, problem->text());
  }
  for (const brdf::Parameter p : given) {
    if (!brdf::parameter_info(p).range) continue;
    if (const auto problem = brdf::range_problem(p, parameter_value(args.material, p))) {
      throw Error(ErrorKind::invalid_argument, parameter_flag(p) + " " + *problem);
    }
  }
  if (app.count("--lmax") > 0 && (app.count("--max-error") > 0 || app.count("--max-lmax") > 0 ||
                                  app.count("--max-error-angle") > 0)) {
    throw Error(ErrorKind::invalid_argument,
                "--lmax fixes the degree; it cannot be combined with --max-error, "
                "--max-error-angle or --max-lmax");
  }
}

std::string default_sidecar(const std::string& output) {
  std::filesystem::path p(output);
  p.replace_extension(".json");
  return p.string();
}

void run_brdf(const CLI::App& app, BrdfArgs args, const Diagnostics& diag) {
  check_material_options(app, args);
  std::string ext = std::filesystem::path(args.job.output).extension().string();
  for (auto& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (ext != ".exr" && ext != ".ktx2") {
    throw Error(ErrorKind::invalid_argument,
                args.job.output + ": the output must be an OpenEXR (.exr) or KTX2 (.ktx2) file");
  }
  if (!args.job.ktx2_output.empty() && io::container_for(args.job.ktx2_output) != io::TextureContainer::ktx2) {
    throw Error(ErrorKind::invalid_argument, args.job.ktx2_output + ": --ktx2-output must end in .ktx2");
  }
  if (args.job.sidecar.empty()) {
    args.job.sidecar = default_sidecar(args.job.output);
    claim_output(diag, "the sidecar", args.job.sidecar);
  }
  if (args.lmax >= 0) args.job.lmax = args.lmax;
  // The default bound is a target, not a demand: when no lmax up to the default --max-lmax
  // meets it (glossy GGX at grazing views), bake at --max-lmax and say what it reaches.
  // A bound the user states fails with exit status 5 instead.
  if (app.count("--max-error") + app.count("--max-error-angle") + app.count("--max-lmax") == 0) {
    args.job.unreachable = brdf::Unreachable::use_max_lmax;
  }
  args.job.exec.cancel = diag.cancel;
  if (app.count("--tolerance") == 0) args.job.quadrature.tolerance = bake::default_tolerance(args.material.model);
  if (args.material.model == brdf::ModelKind::measured) record_input(diag, args.material.merl_path);
  if (args.lmax >= 0) record_lmax(diag, args.lmax);
  const brdf::Material material = bake::make_material(args.material);
  bake::BrdfTextureResult r = bake::bake_brdf_texture(material, args.job);
  record_lmax(diag, r.lmax);
  std::vector<io::OutputFile> files{{args.job.output, std::move(r.files.texture)}};
  if (!args.job.ktx2_output.empty()) files.push_back({args.job.ktx2_output, std::move(r.files.ktx2)});
  files.push_back({args.job.sidecar, std::move(r.files.sidecar)});
  write_outputs(diag, files);
  if (r.unconverged > 0) {
    diag.warn(std::to_string(r.unconverged) + " texels did not reach the quadrature tolerance " +
              std::to_string(args.job.quadrature.tolerance) + " (largest estimate " +
              std::to_string(r.max_error_estimate) + "); raise --max-refinement or --tolerance");
  }
  if (r.choice && !r.choice->met) {
    std::ostringstream msg;
    msg << "no lmax <= " << args.job.max_lmax << " keeps the out-of-band BRDF energy within the default "
        << args.job.max_error << " at every texel (at lmax " << r.lmax << " it is "
        << r.choice->out_of_band << " at theta_o "
        << std::acos(std::fmin(1.0, r.choice->worst_wo.z)) * 180.0 / kPi
        << " deg); baked at lmax " << r.lmax
        << "; give --max-error-angle, --max-error or --lmax to choose otherwise";
    diag.warn(msg.str());
  }
  if (!diag.quiet) {
    std::ostringstream msg;
    msg << "lmax " << r.lmax;
    if (r.choice && !r.choice->met) {
      msg << " (the default --max-lmax): out-of-band energy " << r.worst_out_of_band
          << " at the worst texel";
    } else if (r.choice) {
      const double theta = std::acos(std::fmin(1.0, r.choice->worst_wo.z)) * 180.0 / kPi;
      msg << " chosen: out-of-band energy " << r.choice->out_of_band << " <= "
          << args.job.max_error << " at the worst texel (theta_o " << theta << " deg";
      if (args.job.max_error_angle < 90.0) msg << ", texels within " << args.job.max_error_angle << " deg";
      msg << ")";
    } else {
      msg << " given: out-of-band energy " << r.worst_out_of_band << " at the worst texel";
    }
    msg << "; wrote " << args.job.output;
    if (!args.job.ktx2_output.empty()) msg << ", " << args.job.ktx2_output;
    msg << " and " << args.job.sidecar;
    print_message(diag.command, "", msg.str());
  }
}

// The output files (in the order --help lists the options).
void add_file_options(CLI::App& app, bake::BrdfTextureJob& job) {
  app.add_option("-o,--output", job.output,
                 "Output texture: multi-part OpenEXR (.exr) or KTX2 texture array (.ktx2), "
                 "four coefficients per RGBA layer")
      ->required()
      ->type_name("FILE");
  app.add_option("--ktx2-output", job.ktx2_output,
                 "Also write the layers as a KTX2 texture array (.ktx2) to this file")
      ->type_name("FILE");
  app.add_option("--sidecar", job.sidecar,
                 "Output JSON description (default: the output with .json)")
      ->type_name("FILE");
}

// The models' parameters.
void add_material_options(CLI::App& app, const std::shared_ptr<BrdfArgs>& args) {
  app.add_option("--albedo", args->material.albedo,
                 "Directional albedo at normal incidence, 0..1 (lambert, phong, blinn-phong, "
                 "oren-nayar)")
      ->default_str("1");
  app.add_option("--exponent", args->material.exponent,
                 "Specular exponent n >= 0 (phong, blinn-phong)");
  app.add_option("--alpha", args->material.alpha, "GGX alpha, 0.001..1 (ggx)");
  app.add_option_function<double>(
         "--roughness", [args](double r) { args->material.roughness = r; },
         "Perceptual roughness, alpha = roughness^2 (ggx)");
  app.add_option("--f0", args->material.f0, "Fresnel reflectance at normal incidence (ggx)")
      ->default_str("0.04");
  app.add_option("--sigma", args->material.sigma,
                 "Facet slope standard deviation in radians, 0..1.5 (oren-nayar)");
  app.add_option("--merl", args->material.merl_path, "MERL binary BRDF file (measured)")
      ->type_name("FILE");
  add_choice(app, "--merl-lookup", args->material.merl_lookup, brdf::merl_lookups(),
             "Measured table lookup: multilinear, or MERL's reference bin lookup");
}

// The texture's form, size, degree, texel type and quadrature.
void add_texture_options(CLI::App& app, BrdfArgs& args) {
  add_choice(app, "--form", args.job.form, io::texture_forms(),
             "Texture form: R x R paraboloid map, or the N x 1 isotropic table over theta_o");
  app.add_option("--resolution", args.job.resolution,
                 "Texture size: R for the paraboloid (1..4096), N for the isotropic table "
                 "(2..65536)")
      ->default_str("64");
  app.add_option("--lmax", args.lmax, "Highest SH degree (0..64); overrides --max-error")
      ->transform(integer_in(0, 64));
  app.add_option("--max-error", args.job.max_error,
                 "Choose the smallest lmax whose out-of-band BRDF energy fraction at the worst "
                 "texel is at most this")
      ->default_str("0.01");
  app.add_option("--max-error-angle", args.job.max_error_angle,
                 "Apply --max-error to texels whose view is within this many degrees of the "
                 "normal (90: every texel)")
      ->check(number_in(0.0, 90.0, Bound::open))
      ->default_str("90");
  app.add_option("--max-lmax", args.job.max_lmax,
                 "Highest lmax --max-error may choose (0..64)")
      ->transform(integer_in(0, 64))
      ->default_str("32");
  add_choice(app, "--pixel-type", args.job.pixel_type, io::pixel_types(),
             "Texel type: float (RGBA32F) or half (RGBA16F)");
  app.add_option("--tolerance", args.job.quadrature.tolerance,
                 "Quadrature tolerance: absolute on each coefficient, relative on the lobe "
                 "energy (1e-4 for measured)")
      ->check(positive_number())
      ->default_str("1e-06");
  app.add_option("--max-refinement", args.job.quadrature.max_level,
                 "Highest quadrature refinement level (1..16; orders grow 1.3x per level)")
      ->transform(integer_in(1, 16))
      ->default_str("10");
}

}  // namespace

Command setup_brdf(CLI::App& parent) {
  auto args = std::make_shared<BrdfArgs>();
  CLI::App* app = parent.add_subcommand(
      "brdf", "Bake a BRDF into a paraboloid-mapped SH coefficient texture (EXR or KTX2 + JSON sidecar)");
  std::vector<std::pair<std::string, brdf::ModelKind>> model_words;
  for (const brdf::ModelInfo& m : brdf::models()) model_words.emplace_back(std::string(m.name), m.kind);
  add_choice(*app, "--model", args->material.model, model_words, "BRDF model")
      ->required()
      ->default_str("");
  add_file_options(*app, args->job);
  add_material_options(*app, args);
  add_texture_options(*app, *args);
  add_exec_options(*app, args->job.exec);
  add_output_options(*app);
  return {app, [args, app](const Diagnostics& diag) { run_brdf(*app, *args, diag); }};
}

}  // namespace shbake::cli
