find_package(Catch2 REQUIRED)
include(Catch)

add_executable(shbake_tests
  support/main.cpp
  support/hdri.cpp
  support/hemisphere.cpp
  support/maps.cpp
  support/merl_writer.cpp
  support/run.cpp
  support/schema.cpp
  support/temp_dir.cpp
  support/zonal.cpp
  unit/core/axes_test.cpp
  unit/core/gauss_legendre_test.cpp
  unit/core/parallel_test.cpp
  unit/core/sha256_test.cpp
  unit/sh/basis_test.cpp
  unit/sh/z_rotation_test.cpp
  unit/brdf/degree_test.cpp
  unit/brdf/lobe_quadrature_test.cpp
  unit/brdf/merl_test.cpp
  unit/brdf/models_test.cpp
  unit/brdf/sh_texture_test.cpp
  unit/brdf/shading_test.cpp
  unit/envmap/latlong_test.cpp
  unit/envmap/paraboloid_test.cpp
  unit/envmap/project_test.cpp
  unit/io/coeff_json_test.cpp
  unit/io/files_test.cpp
  unit/io/image_reader_test.cpp
  cli/brdf_cli_test.cpp
  cli/docs_test.cpp
  cli/errors_cli_test.cpp
  cli/project_cli_test.cpp
)
target_include_directories(shbake_tests PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(shbake_tests PRIVATE
  shbake_core shbake_test_warnings shbake_fp Catch2::Catch2
  PkgConfig::OIIO PkgConfig::OPENEXR nlohmann_json::nlohmann_json)
target_compile_definitions(shbake_tests PRIVATE
  SHBAKE_TEST_EXE="$<TARGET_FILE:shbake>"
  SHBAKE_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SHBAKE_TEST_HDRI_DIR="${PROJECT_SOURCE_DIR}/../shared/hdri")
shbake_sanitize(shbake_tests)
add_dependencies(shbake_tests shbake)

catch_discover_tests(shbake_tests)
