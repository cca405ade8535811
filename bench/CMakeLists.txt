# Benchmarks: run by hand (never by ctest); see docs/performance.md. They are not part of
# the default build (the README's test command does not wait for them): build one with
# --target bench_NAME, or all with --target benches (.ci/run does, so they keep building
# with warnings as errors). Their shared helpers are compiled once, into bench_common.
add_custom_target(benches)
add_library(bench_common STATIC EXCLUDE_FROM_ALL bench_util.cpp map_files.cpp plot_png.cpp)
target_include_directories(bench_common PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(bench_common PUBLIC shbake_core shbake_fp PRIVATE shbake_test_warnings PkgConfig::OIIO)

function(shbake_bench name)
  add_executable(${name} EXCLUDE_FROM_ALL ${ARGN})
  add_dependencies(benches ${name})
  target_link_libraries(${name} PRIVATE bench_common shbake_test_warnings)
endfunction()

shbake_bench(bench_project bench_project.cpp)
target_link_libraries(bench_project PRIVATE PkgConfig::OIIO)
target_compile_definitions(bench_project PRIVATE
  SHBAKE_BENCH_HDRI_DIR="${PROJECT_SOURCE_DIR}/../shared/hdri")

shbake_bench(bench_color bench_color.cpp)
shbake_bench(bench_rotation bench_rotation.cpp)
shbake_bench(bench_memory bench_memory.cpp)
target_link_libraries(bench_memory PRIVATE PkgConfig::OIIO)
target_compile_definitions(bench_memory PRIVATE SHBAKE_BENCH_EXE="$<TARGET_FILE:shbake>")
add_dependencies(bench_memory shbake)
shbake_bench(bench_irradiance bench_irradiance.cpp)
target_compile_definitions(bench_irradiance PRIVATE
  SHBAKE_BENCH_HDRI_DIR="${PROJECT_SOURCE_DIR}/../shared/hdri"
  SHBAKE_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
shbake_bench(bench_tradeoff bench_tradeoff.cpp tradeoff_maps.cpp cmgen_compare.cpp)
target_link_libraries(bench_tradeoff PRIVATE PkgConfig::OIIO)
target_compile_definitions(bench_tradeoff PRIVATE
  SHBAKE_BENCH_HDRI_DIR="${PROJECT_SOURCE_DIR}/../shared/hdri"
  SHBAKE_BENCH_EXE="$<TARGET_FILE:shbake>")
add_dependencies(bench_tradeoff shbake)
shbake_bench(bench_representations bench_representations.cpp)
target_link_libraries(bench_representations PRIVATE PkgConfig::OIIO)
target_compile_definitions(bench_representations PRIVATE
  SHBAKE_BENCH_HDRI_DIR="${PROJECT_SOURCE_DIR}/../shared/hdri"
  SHBAKE_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
shbake_bench(bench_brdf bench_brdf.cpp)
shbake_bench(bench_separable bench_separable.cpp)
shbake_bench(bench_decode bench_decode.cpp)
target_link_libraries(bench_decode PRIVATE PkgConfig::OIIO)
target_compile_definitions(bench_decode PRIVATE
  SHBAKE_BENCH_HDRI_DIR="${PROJECT_SOURCE_DIR}/../shared/hdri"
  SHBAKE_BENCH_EXE="$<TARGET_FILE:shbake>")
add_dependencies(bench_decode shbake)
shbake_bench(bench_kernel bench_kernel.cpp)
# The shbake side of bench/peers (shbake against cmgen, ducc0 and the streaming read).
shbake_bench(bench_ducc bench_ducc.cpp)
shbake_bench(bench_map_exr bench_map_exr.cpp)
target_link_libraries(bench_map_exr PRIVATE PkgConfig::OIIO)
# Needs the GL renderer of the tests (tests/render/gl_render) and glslangValidator.
if(TARGET gl_render AND SHBAKE_GLSLANG_VALIDATOR)
  shbake_bench(bench_glossy_shader bench_glossy_shader.cpp)
  target_link_libraries(bench_glossy_shader PRIVATE nlohmann_json::nlohmann_json)
  target_compile_definitions(bench_glossy_shader PRIVATE
    SHBAKE_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SHBAKE_BENCH_GL_RENDER="$<TARGET_FILE:gl_render>"
    SHBAKE_BENCH_GLSLANG="${SHBAKE_GLSLANG_VALIDATOR}")
  add_dependencies(bench_glossy_shader gl_render)
endif()
