configure_file(core/version.h.in "${CMAKE_CURRENT_BINARY_DIR}/generated/core/version.h" @ONLY)
set(shbake_generated "${CMAKE_CURRENT_BINARY_DIR}/generated")

# Layers (docs/hacking.md, "Layers"). Each folder compiles against an include root of its own,
# a directory in the build tree holding links to the folders it may include and no others,
# so that including a higher layer ("io/files.h" in src/sh) fails to build: file not found.
#   math:  core <- sh <- envmap <- brdf, targets   the library shbake_math
#   io     (math + io)                             shbake_io, the only user of OpenEXR,
#                                                  OpenColorIO, nlohmann-json (and OpenImageIO,
#                                                  through the module below)
#   bake   (io + bake)                             shbake_bake
#   cli    (everything)                            the executable shbake, the only user of CLI11
# A relative include ("../io/files.h") would get round the roots; tests/cli/layers_test.cpp
# refuses it and checks the same table.
set(shbake_layer_roots "${CMAKE_CURRENT_BINARY_DIR}/layers")
function(shbake_layer_root name)
  set(root "${shbake_layer_roots}/${name}")
  file(REMOVE_RECURSE "${root}")
  file(MAKE_DIRECTORY "${root}")
  foreach(folder IN LISTS ARGN)
    file(CREATE_LINK "${CMAKE_CURRENT_SOURCE_DIR}/${folder}" "${root}/${folder}" SYMBOLIC)
  endforeach()
endfunction()
shbake_layer_root(core core)
shbake_layer_root(sh core sh)
shbake_layer_root(envmap core sh envmap)
shbake_layer_root(brdf core sh envmap brdf)
shbake_layer_root(targets core sh envmap targets)
shbake_layer_root(io core sh envmap brdf targets io)
shbake_layer_root(bake core sh envmap brdf targets io bake)
shbake_layer_root(cli core sh envmap brdf targets io bake cli)

# The folders of the math library, each an object library compiled against its own root.
function(shbake_math_part folder)
  add_library(shbake_math_${folder} OBJECT ${ARGN})
  target_include_directories(shbake_math_${folder} PRIVATE "${shbake_layer_roots}/${folder}" "${shbake_generated}")
  target_compile_features(shbake_math_${folder} PRIVATE cxx_std_20)
  target_link_libraries(shbake_math_${folder} PRIVATE Threads::Threads shbake_warnings shbake_fp)
  shbake_sanitize(shbake_math_${folder})
endfunction()

shbake_math_part(core
  core/axes.cpp
  core/cancel.cpp
  core/colorimetry.cpp
  core/error.cpp
  core/gauss_legendre.cpp
  core/real_fft.cpp
  core/isa.cpp
  core/buffer.cpp
  core/parallel.cpp
  core/rotation.cpp
  core/sha256.cpp
  core/text.cpp
)
shbake_math_part(sh
  sh/basis.cpp
  sh/basis_fixed.cpp
  sh/coeffs.cpp
  sh/rotation.cpp
  sh/rotation_ir.cpp
  sh/rotation_zxzxz.cpp
  sh/rotation_banded.cpp
  sh/polar_permutation.cpp
  sh/normalization.cpp
  sh/evaluate.cpp
  sh/evaluate_many.cpp
  sh/irradiance.cpp
  sh/sphere_min.cpp
  sh/window.cpp
  sh/ambient_cube.cpp
  sh/dense_solve.cpp
  sh/nonneg_fit.cpp
  sh/representation.cpp
  sh/representation_error.cpp
  sh/sphere_samples.cpp
  sh/z_rotation.cpp
)
shbake_math_part(envmap
  envmap/cube.cpp
  envmap/latlong.cpp
  envmap/latlong_rows.cpp
  envmap/latlong_transform.cpp
  envmap/ring_legendre.cpp
  envmap/paraboloid.cpp
  envmap/direction_grid.cpp
  envmap/probe.cpp
  envmap/project.cpp
  envmap/projection_method.cpp
  envmap/quality_projection.cpp
  envmap/downsample.cpp
  envmap/project_reduced.cpp
  envmap/quality.cpp
  envmap/sun.cpp
  envmap/texel_policy.cpp
  envmap/irradiance_reference.cpp
)
shbake_math_part(brdf
  brdf/cosine_sh_sum.cpp
  brdf/degree.cpp
  brdf/lobe_quadrature.cpp
  brdf/material.cpp
  brdf/model_table.cpp
  brdf/merl.cpp
  brdf/models.cpp
  brdf/sh_texture.cpp
  brdf/glossy_shading.cpp
  brdf/glossy_reference.cpp
)
shbake_math_part(targets
  targets/frame.cpp
  targets/targets.cpp
  targets/lights.cpp
)
# The math library: no image, colour, JSON or CLI dependency.
add_library(shbake_math STATIC
  $<TARGET_OBJECTS:shbake_math_core> $<TARGET_OBJECTS:shbake_math_sh> $<TARGET_OBJECTS:shbake_math_envmap>
  $<TARGET_OBJECTS:shbake_math_brdf> $<TARGET_OBJECTS:shbake_math_targets>)
target_compile_features(shbake_math PUBLIC cxx_std_20)
target_link_libraries(shbake_math PUBLIC Threads::Threads)

# Files and formats. OpenEXR, OpenColorIO and nlohmann-json are PRIVATE: no io header that a
# higher layer includes names them. OpenImageIO is not linked: src/io/oiio/ is built as the
# module libshbake-oiio.so, loaded when a run needs it (io/oiio_module.h), so that a process
# does not pay OpenImageIO's start-up.
add_library(shbake_io STATIC
  io/brdf_texture.cpp
  io/brdf_texture_encode.cpp
  io/brdf_layers.cpp
  io/exr_parts.cpp
  io/ktx2.cpp
  io/coeff_json.cpp
  io/coeff_convention.cpp
  io/json_input.cpp
  io/color.cpp
  io/color_apply.cpp
  io/color_builtin.cpp
  io/rotation_table_io.cpp
  io/irradiance_json.cpp
  io/records.cpp
  io/target_json.cpp
  io/target_lights.cpp
  io/target_read.cpp
  io/target_read_scene.cpp
  io/target_read_engines.cpp
  io/target_read_filament.cpp
  io/shader_text.cpp
  io/representation_shader.cpp
  io/representation_json.cpp
  io/json_text.cpp
  io/files.cpp
  io/files_input.cpp
  io/run_paths.cpp
  io/depfile.cpp
  io/run_report.cpp
  io/image_reader.cpp
  io/channel_choice.cpp
  io/exr_source.cpp
  io/exr_header_scan.cpp
  io/rgbe_header.cpp
  io/rgbe_source.cpp
  io/oiio_module.cpp
  io/info_report.cpp
  io/verify_report.cpp
  io/image_encode.cpp
  io/preview_files.cpp
  io/brdf_texture_read.cpp
  io/merl_file.cpp
  io/manifest_json.cpp
  io/bake_record.cpp
  io/bake_plan.cpp
)
target_include_directories(shbake_io PRIVATE "${shbake_layer_roots}/io" "${shbake_generated}")
target_compile_features(shbake_io PRIVATE cxx_std_20)
target_link_libraries(shbake_io
  PUBLIC shbake_math
  PRIVATE shbake_warnings shbake_fp PkgConfig::OPENEXR PkgConfig::OCIO nlohmann_json::nlohmann_json
    ${CMAKE_DL_LIBS})
shbake_sanitize(shbake_io)

# The pipelines of the subcommands on files.
add_library(shbake_bake STATIC
  bake/inspect_map.cpp
  bake/layout_choice.cpp
  bake/manifest_plan.cpp
  bake/manifest_plan_environment.cpp
  bake/manifest_plan_material.cpp
  bake/manifest_bake.cpp
  bake/brdf_texture.cpp
  bake/project_map.cpp
  bake/strip_queue.cpp
  bake/rotate_coeffs.cpp
  bake/rotation_table.cpp
  bake/irradiance.cpp
  bake/representations.cpp
  bake/representation_targets.cpp
  bake/irradiance_check.cpp
  bake/verify.cpp
  bake/verify_file.cpp
  bake/preview.cpp
  bake/preview_irradiance.cpp
  bake/preview_glossy.cpp
)
target_include_directories(shbake_bake PRIVATE "${shbake_layer_roots}/bake" "${shbake_generated}")
target_compile_features(shbake_bake PRIVATE cxx_std_20)
target_link_libraries(shbake_bake PUBLIC shbake_io PRIVATE shbake_warnings shbake_fp)
shbake_sanitize(shbake_bake)

# Every library layer and the whole include root, for the tests, benchmarks and fuzz targets
# (the name is older than the layers).
add_library(shbake_core INTERFACE)
target_include_directories(shbake_core INTERFACE "${shbake_layer_roots}/cli" "${shbake_generated}")
target_compile_features(shbake_core INTERFACE cxx_std_20)
target_link_libraries(shbake_core INTERFACE shbake_bake)

# Build time under sanitizers (CI builds three of them): the row kernel's unit loop,
# compiled three times with everything inlined, took 95 s under GCC's ASan + UBSan at -O2
# and 27 s at -O1 (arithmetic and results are the same: explicit fused multiply-adds,
# -ffp-contract=off), and 135 s under Clang's ASan + UBSan whatever the -O level, 21 s with
# ASan alone. The fuzz targets never run the kernel, so their build leaves UBSan out of it.
if(SHBAKE_SANITIZE)
  set(row_kernel_options -O1)
  if(SHBAKE_BUILD_FUZZ)
    list(APPEND row_kernel_options -fno-sanitize=undefined)
  endif()
  set_source_files_properties(envmap/latlong_rows.cpp PROPERTIES COMPILE_OPTIONS "${row_kernel_options}")
endif()

# OpenImageIO's decoders and encoders, dlopen()ed by shbake_io (part of the io layer). Found through the run path
# of every executable: ${SHBAKE_MODULE_DIR} in the build tree, lib/shbake when installed.
add_library(shbake_oiio MODULE
  io/oiio/module.cpp
  io/oiio/oiio_source.cpp
  io/oiio/oiio_encode.cpp
  core/text.cpp
)
set_target_properties(shbake_oiio PROPERTIES
  OUTPUT_NAME shbake-oiio
  LIBRARY_OUTPUT_DIRECTORY "${SHBAKE_MODULE_DIR}"
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(shbake_oiio PRIVATE "${shbake_layer_roots}/io" "${shbake_generated}")
target_compile_features(shbake_oiio PRIVATE cxx_std_20)
target_link_libraries(shbake_oiio PRIVATE shbake_warnings shbake_fp PkgConfig::OIIO)
shbake_sanitize(shbake_oiio)
add_dependencies(shbake_io shbake_oiio)

add_executable(shbake
  cli/main.cpp
  cli/map_options.cpp
  cli/cmd_brdf.cpp
  cli/cmd_project.cpp
  cli/cmd_rotate.cpp
  cli/cmd_rotation_table.cpp
  cli/cmd_info.cpp
  cli/cmd_irradiance.cpp
  cli/irradiance_representations.cpp
  cli/target_outputs.cpp
  cli/cmd_completion.cpp
  cli/cmd_bake.cpp
  cli/progress.cpp
  cli/ranges.cpp
  cli/usage_errors.cpp
  cli/completion.cpp
  cli/output_options.cpp
  cli/run_command.cpp
  cli/signals.cpp
  cli/cmd_verify.cpp
  cli/cmd_preview.cpp
)
target_include_directories(shbake PRIVATE "${shbake_layer_roots}/cli" "${shbake_generated}")
target_link_libraries(shbake PRIVATE shbake_bake shbake_warnings shbake_fp CLI11::CLI11)
set_target_properties(shbake PROPERTIES INSTALL_RPATH "$ORIGIN/../lib/shbake")
shbake_sanitize(shbake)
# Under sanitizers and in the release preset (SHBAKE_CLI_UNITY) the subcommands are
# compiled in three unity batches: each file instantiates much of CLI11 (header-only),
# which took 300 s of CPU for the 17 files under ASan + UBSan and takes 90 s batched (at
# -O3: 140 s and 28 s). The dev and ci presets compile them one by one, which also checks
# that every file includes what it uses.
if(SHBAKE_SANITIZE OR SHBAKE_CLI_UNITY)
  set_target_properties(shbake PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 6)
endif()

install(TARGETS shbake RUNTIME DESTINATION bin)
install(TARGETS shbake_oiio LIBRARY DESTINATION lib/shbake)
# The run-time files users copy into an engine (shaders/README.md).
install(DIRECTORY "${PROJECT_SOURCE_DIR}/shaders/" DESTINATION share/shbake/shaders)
