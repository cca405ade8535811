find_package(Catch2 REQUIRED)
include(Catch)

set(SHBAKE_TEST_SUPPORT_SOURCES
  support/main.cpp
  support/glossy_bound.cpp
  support/glossy_scene.cpp
  support/preview_image.cpp
  support/brdf_texture_files.cpp
  support/hdri.cpp
  support/layout_dirs.cpp
  support/engine_frames.cpp
  support/engines.cpp
  support/render.cpp
  support/hemisphere.cpp
  support/json_checks.cpp
  support/maps.cpp
  support/merl_writer.cpp
  support/raw_images.cpp
  support/read_rows.cpp
  support/run.cpp
  support/schema.cpp
  support/sphere.cpp
  support/temp_dir.cpp
  support/zonal.cpp
  support/tools.cpp
)
set(SHBAKE_TEST_SOURCES
  # First: ctest numbers the tests in this order and, before it has timings of its own (a
  # fresh CI clone), starts them in that order; the extremes (lmax 2800, a 16384 x 8192
  # map) are the longest and should run beside the others rather than last, alone.
  cli/extremes_cli_test.cpp
  unit/core/axes_test.cpp
  unit/core/cancel_test.cpp
  unit/core/colorimetry_test.cpp
  unit/core/gauss_legendre_test.cpp
  unit/core/real_fft_test.cpp
  unit/core/buffer_test.cpp
  unit/core/parallel_test.cpp
  unit/core/rotation_test.cpp
  unit/core/sha256_test.cpp
  unit/core/text_test.cpp
  unit/sh/basis_test.cpp
  unit/sh/evaluate_many_test.cpp
  unit/sh/rotation_test.cpp
  unit/sh/rotation_banded_test.cpp
  unit/sh/polar_permutation_test.cpp
  unit/sh/normalization_test.cpp
  unit/sh/irradiance_test.cpp
  unit/sh/window_test.cpp
  unit/sh/representation_test.cpp
  unit/sh/nonneg_fit_test.cpp
  unit/sh/z_rotation_test.cpp
  unit/sh/coeffs_test.cpp
  unit/brdf/degree_test.cpp
  unit/brdf/lobe_quadrature_test.cpp
  unit/brdf/merl_test.cpp
  unit/brdf/models_test.cpp
  unit/brdf/model_table_test.cpp
  unit/brdf/sh_texture_test.cpp
  unit/brdf/shading_test.cpp
  unit/brdf/glossy_shading_test.cpp
  unit/envmap/latlong_test.cpp
  unit/envmap/latlong_rows_test.cpp
  unit/envmap/latlong_transform_test.cpp
  unit/envmap/paraboloid_test.cpp
  unit/envmap/direction_grid_test.cpp
  unit/envmap/project_rotation_test.cpp
  unit/bake/layout_choice_test.cpp
  unit/envmap/cube_test.cpp
  unit/envmap/layout_agreement_test.cpp
  unit/envmap/probe_test.cpp
  unit/envmap/project_test.cpp
  unit/envmap/texel_policy_test.cpp
  unit/envmap/downsample_test.cpp
  unit/envmap/project_extremes_test.cpp
  unit/bake/irradiance_bruteforce_test.cpp
  unit/envmap/irradiance_reference_test.cpp
  unit/bake/irradiance_check_test.cpp
  unit/bake/verify_test.cpp
  unit/bake/window_hdri_test.cpp
  unit/bake/sun_test.cpp
  unit/bake/representations_test.cpp
  unit/bake/project_map_test.cpp
  unit/envmap/projection_method_test.cpp
  unit/bake/strip_queue_test.cpp
  unit/envmap/quality_projection_test.cpp
  unit/io/coeff_json_test.cpp
  unit/io/coeff_convention_test.cpp
  unit/io/json_input_test.cpp
  unit/io/json_text_test.cpp
  unit/io/schema_records_test.cpp
  unit/io/color_test.cpp
  unit/io/rotation_io_test.cpp
  unit/io/ktx2_test.cpp
  unit/io/image_encode_test.cpp
  unit/targets/targets_test.cpp
  unit/targets/inverse_test.cpp
  unit/io/target_read_test.cpp
  unit/io/files_test.cpp
  unit/io/run_paths_test.cpp
  unit/io/irradiance_json_test.cpp
  unit/io/representation_shader_test.cpp
  unit/io/depfile_test.cpp
  unit/io/run_report_test.cpp
  unit/io/manifest_json_test.cpp
  unit/io/image_reader_test.cpp
  unit/io/image_decoder_test.cpp
  unit/io/image_inputs_test.cpp
  unit/io/exr_header_scan_test.cpp
  cli/bake_cli_test.cpp
  cli/bake_budget_cli_test.cpp
  cli/bake_examples_test.cpp
  cli/brdf_cli_test.cpp
  cli/docs_test.cpp
  cli/word_tables_test.cpp
  cli/doc_links_test.cpp
  cli/layers_test.cpp
  cli/test_namespaces_test.cpp
  cli/source_size_test.cpp
  cli/build_cli_test.cpp
  cli/completion_cli_test.cpp
  cli/errors_cli_test.cpp
  cli/usage_cli_test.cpp
  cli/color_cli_test.cpp
  cli/info_cli_test.cpp
  cli/decoder_cli_test.cpp
  cli/inputs_cli_test.cpp
  cli/layouts_cli_test.cpp
  cli/project_cli_test.cpp
  cli/quality_cli_test.cpp
  cli/separable_cli_test.cpp
  cli/rotate_cli_test.cpp
  cli/json_input_cli_test.cpp
  cli/rotation_table_cli_test.cpp
  cli/irradiance_cli_test.cpp
  cli/irradiance_targets_cli_test.cpp
  cli/irradiance_fit_cli_test.cpp
  cli/engines_cli_test.cpp
  cli/shader_cli_test.cpp
  cli/runtime_shaders_test.cpp
  cli/glossy_render_test.cpp
  cli/shader_render_test.cpp
  cli/representations_cli_test.cpp
  cli/verify_cli_test.cpp
  cli/preview_cli_test.cpp
  cli/preview_glossy_cli_test.cpp
  cli/malformed_cli_test.cpp
  cli/output_safety_cli_test.cpp
  cli/signals_cli_test.cpp
  cli/no_shell_cli_test.cpp
  cli/load_cli_test.cpp
)
# The tests of threaded code: parallel_for and cancellation, the kernels that split work
# over threads (row kernel, separable transform, per-texel projection, downsampling,
# irradiance reference, verify, BRDF textures, SH windowing), the strip queue that
# overlaps decoding with projection, and CLI runs with --threads, signals and bakes.
# SHBAKE_TEST_SUBSET=threads builds only these (the tsan preset: ThreadSanitizer slows
# everything down 5-15x; the other tests run the same threaded code less directly and are
# covered under ASan+UBSan).
set(SHBAKE_THREAD_TEST_SOURCES
  unit/core/parallel_test.cpp
  unit/core/cancel_test.cpp
  unit/sh/window_test.cpp
  unit/sh/rotation_banded_test.cpp
  unit/envmap/latlong_rows_test.cpp
  unit/envmap/latlong_transform_test.cpp
  unit/envmap/project_test.cpp
  unit/envmap/downsample_test.cpp
  unit/envmap/project_extremes_test.cpp
  unit/envmap/irradiance_reference_test.cpp
  unit/bake/verify_test.cpp
  unit/bake/project_map_test.cpp
  unit/envmap/projection_method_test.cpp
  unit/bake/strip_queue_test.cpp
  unit/brdf/sh_texture_test.cpp
  cli/project_cli_test.cpp
  cli/output_safety_cli_test.cpp
  cli/load_cli_test.cpp
)
set(SHBAKE_TEST_SUBSET "" CACHE STRING "Tests to build: empty for all, threads for the threaded subset (tsan)")
if(SHBAKE_TEST_SUBSET STREQUAL "threads")
  set(shbake_test_sources ${SHBAKE_THREAD_TEST_SOURCES})
elseif(SHBAKE_TEST_SUBSET STREQUAL "")
  set(shbake_test_sources ${SHBAKE_TEST_SOURCES})
else()
  message(FATAL_ERROR "SHBAKE_TEST_SUBSET must be empty or threads, not ${SHBAKE_TEST_SUBSET}")
endif()
# The test code is compiled for build time, not speed: the library and the executable under
# test keep their optimisation. In optimised builds without sanitizers (the release and ci
# presets) most test files, which run commands and compare results, are compiled at -O0
# (half the CPU time of -O1); the shared support code and the files that carry heavy
# reference computations of their own (brute-force integrals, long-double DFTs, streaming
# reads of 200 MB outputs) are an object library at -O1, since at -O0 they ran 2-7 times
# longer (the brute-force representation errors 22 s -> 93 s). Under sanitizers every test
# file is compiled at -O1 (half the time of -O2 -g under ASan+UBSan: bake_cli_test.cpp 29 s
# instead of 62 s); Debug keeps -O0.
set(SHBAKE_TEST_OPTIMIZED_SOURCES
  cli/extremes_cli_test.cpp
  cli/glossy_render_test.cpp
  cli/preview_glossy_cli_test.cpp
  cli/representations_cli_test.cpp
  cli/rotation_table_cli_test.cpp
  unit/bake/irradiance_bruteforce_test.cpp
  unit/bake/representations_test.cpp
  unit/core/real_fft_test.cpp
  unit/envmap/downsample_test.cpp
  unit/envmap/irradiance_reference_test.cpp
  unit/io/json_input_test.cpp
  unit/sh/evaluate_many_test.cpp
)
set(shbake_test_targets shbake_tests)
if(NOT SHBAKE_SANITIZE AND NOT CMAKE_BUILD_TYPE STREQUAL "Debug")
  set(shbake_test_heavy ${SHBAKE_TEST_SUPPORT_SOURCES})
  list(REMOVE_ITEM shbake_test_heavy support/main.cpp)
  foreach(f IN LISTS SHBAKE_TEST_OPTIMIZED_SOURCES)
    if(f IN_LIST shbake_test_sources)
      list(APPEND shbake_test_heavy ${f})
      list(REMOVE_ITEM shbake_test_sources ${f})
    endif()
  endforeach()
  add_library(shbake_test_objects OBJECT ${shbake_test_heavy})
  target_compile_options(shbake_test_objects PRIVATE -O1)
  add_executable(shbake_tests support/main.cpp ${shbake_test_sources})
  target_compile_options(shbake_tests PRIVATE -O0)
  target_link_libraries(shbake_tests PRIVATE shbake_test_objects)
  list(APPEND shbake_test_targets shbake_test_objects)
else()
  add_executable(shbake_tests ${SHBAKE_TEST_SUPPORT_SOURCES} ${shbake_test_sources})
  target_compile_options(shbake_tests PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O1>)
endif()
foreach(t IN LISTS shbake_test_targets)
  target_include_directories(${t} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_link_libraries(${t} PRIVATE
    shbake_core shbake_test_warnings shbake_fp Catch2::Catch2
    PkgConfig::OIIO PkgConfig::OPENEXR PkgConfig::OCIO nlohmann_json::nlohmann_json)
endforeach()
# glslangValidator (Debian package glslang-tools) compiles the GLSL/HLSL snippets in tests.
find_program(SHBAKE_GLSLANG_VALIDATOR glslangValidator)
if(NOT SHBAKE_GLSLANG_VALIDATOR)
  set(SHBAKE_GLSLANG_VALIDATOR "")
endif()
# The engines whose own code checks the target files (tests/engines): Node with the npm
# packages pinned in tests/engines/package-lock.json (tools/quickstart runs npm ci there),
# and a Filament program linked against Debian's libfilament-dev. A missing one is a visible
# skip, and a failure under CI=true (tests/support/engines.h).
find_program(SHBAKE_NODE node)
if(NOT SHBAKE_NODE)
  set(SHBAKE_NODE "")
endif()
find_package(filament CONFIG QUIET)
set(SHBAKE_FILAMENT_PROBE "")
if(filament_FOUND AND NOT SHBAKE_TEST_SUBSET STREQUAL "threads")
  add_executable(filament_probe engines/filament_probe.cpp)
  target_link_libraries(filament_probe PRIVATE filament::filament shbake_test_warnings)
  target_compile_features(filament_probe PRIVATE cxx_std_20)
  set(SHBAKE_FILAMENT_PROBE "$<TARGET_FILE:filament_probe>")
  add_dependencies(shbake_tests filament_probe)
endif()
# The run-time files users copy (shaders/): the C99 rotation-table reader, built as the C
# program rotation_table_dump that the tests compare with their own reader, and gl_render,
# which draws the shaders on a real OpenGL driver through EGL (Mesa's llvmpipe in CI: Debian's
# libegl-dev and libgl1-mesa-dri). A missing driver is a visible skip, a failure under CI=true.
set(SHBAKE_RT_DUMP "")
set(SHBAKE_GL_RENDER "")
if(NOT SHBAKE_TEST_SUBSET STREQUAL "threads")
  enable_language(C)
  add_executable(rotation_table_dump render/rotation_table_dump.c "${PROJECT_SOURCE_DIR}/shaders/shbake_rotation_table.c")
  set_target_properties(rotation_table_dump PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_include_directories(rotation_table_dump PRIVATE "${PROJECT_SOURCE_DIR}/shaders")
  target_link_libraries(rotation_table_dump PRIVATE shbake_test_warnings)
  set(SHBAKE_RT_DUMP "$<TARGET_FILE:rotation_table_dump>")
  add_dependencies(shbake_tests rotation_table_dump)
  find_package(OpenGL COMPONENTS OpenGL EGL)
  if(OpenGL_OpenGL_FOUND AND OpenGL_EGL_FOUND)
    add_executable(gl_render render/gl_render.cpp "${PROJECT_SOURCE_DIR}/shaders/shbake_rotation_table.c")
    target_include_directories(gl_render PRIVATE "${PROJECT_SOURCE_DIR}/shaders")
    target_link_libraries(gl_render PRIVATE OpenGL::OpenGL OpenGL::EGL nlohmann_json::nlohmann_json shbake_test_warnings)
    target_compile_features(gl_render PRIVATE cxx_std_20)
    set(SHBAKE_GL_RENDER "$<TARGET_FILE:gl_render>")
    add_dependencies(shbake_tests gl_render)
  endif()
endif()
set_source_files_properties(support/render.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON
  COMPILE_DEFINITIONS "SHBAKE_TEST_GL_RENDER=\"${SHBAKE_GL_RENDER}\";SHBAKE_TEST_RT_DUMP=\"${SHBAKE_RT_DUMP}\"")
# Only support/engines.cpp sees these (so that finding or losing an engine rebuilds one file).
set_source_files_properties(support/engines.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON
  COMPILE_DEFINITIONS "SHBAKE_TEST_NODE=\"${SHBAKE_NODE}\";SHBAKE_TEST_FILAMENT_PROBE=\"${SHBAKE_FILAMENT_PROBE}\"")
# The representation snippets' HLSL is also run as C++ with this compiler.
set_source_files_properties(unit/io/representation_shader_test.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON
  COMPILE_DEFINITIONS "SHBAKE_TEST_CXX=\"${CMAKE_CXX_COMPILER}\"")
foreach(t IN LISTS shbake_test_targets)
target_compile_definitions(${t} PRIVATE
  SHBAKE_TEST_GLSLANG="${SHBAKE_GLSLANG_VALIDATOR}"
  SHBAKE_TEST_EXE="$<TARGET_FILE:shbake>"
  SHBAKE_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  # 1 in optimised builds: tests too slow for a Debug build (a 16384 x 8192 map through every
  # command, lmax 2800 end to end) run there only, visibly skipped in Debug.
  SHBAKE_TEST_OPTIMIZED=$<IF:$<CONFIG:Debug>,0,1>
  SHBAKE_TEST_HDRI_DIR="${PROJECT_SOURCE_DIR}/../shared/hdri")
shbake_sanitize(${t})
# Catch2 and nlohmann/json are parsed once for all test files (precompiled), not once per
# file.
target_precompile_headers(${t} PRIVATE <catch2/catch.hpp> <nlohmann/json.hpp>)
endforeach()
add_dependencies(shbake_tests shbake)
# support/main.cpp defines CATCH_CONFIG_MAIN before it includes Catch2, so it is compiled
# without the precompiled header.
set_source_files_properties(support/main.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
# Under sanitizers and in the release preset (SHBAKE_CLI_UNITY) the test files are also
# compiled in unity batches of 8: each file's fixed cost (the precompiled header, Catch2's
# registrations, the support headers) is about 1 s of the 3 s a file takes. Every test file
# keeps its names in a namespace of its own (t_ and its path), so that files of one batch
# cannot collide; the support sources and main.cpp are compiled one by one. The dev and ci
# presets compile every file alone, which checks that each includes what it uses.
if(SHBAKE_SANITIZE OR SHBAKE_CLI_UNITY)
  set_target_properties(${shbake_test_targets} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  set_source_files_properties(support/main.cpp ${SHBAKE_TEST_SUPPORT_SOURCES} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
endif()

# A developer's own $OCIO must not change what the tests see; tests that want it set it.
# -w NoTests: a test whose name ctest split (CMake lists split at ';') matches nothing and
# must fail rather than pass silently.
# Test cases tagged [slow] (large numerics end to end, a minute or more under sanitizers)
# get the ctest label `slow`, which the asan-ubsan and tsan test presets leave out: CI runs
# them in its release stage (docs/hacking.md#ci). They are discovered first: ctest numbers
# tests in discovery order and, with no timings of its own yet (a fresh clone), starts them
# in that order, so the longest run beside the others instead of alone at the end.
catch_discover_tests(shbake_tests TEST_SPEC "[slow]" EXTRA_ARGS -w NoTests PROPERTIES ENVIRONMENT "OCIO=" LABELS slow)
catch_discover_tests(shbake_tests TEST_SPEC "~[slow]" EXTRA_ARGS -w NoTests PROPERTIES ENVIRONMENT "OCIO=")

# The installation and the Debian package (cmake/shbake_install.cmake) from a staging folder.
if(SHBAKE_TEST_SUBSET STREQUAL "")
  add_test(NAME install.staging
           COMMAND "${CMAKE_COMMAND}" -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DSTAGE=${CMAKE_CURRENT_BINARY_DIR}/install-staging
                   -P "${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake")
  set_tests_properties(install.staging PROPERTIES ENVIRONMENT "OCIO=" LABELS install)
endif()

# ctest splits a discovered test name at ';' into two tests that match nothing, so a test
# name with one would never run: refuse it.
# (--list-test-names-only exits with the number of tests, hence the shell.)
add_test(NAME "no test name holds a semicolon"
         COMMAND sh -c "$<TARGET_FILE:shbake_tests> --list-test-names-only | grep ';' && exit 1 || exit 0")
