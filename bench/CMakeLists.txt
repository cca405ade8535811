# Benchmarks: built with the project, run by hand (never by ctest); see docs/performance.md.
add_executable(bench_project bench_project.cpp bench_util.cpp)
target_include_directories(bench_project PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(bench_project PRIVATE shbake_core shbake_test_warnings shbake_fp PkgConfig::OIIO)
target_compile_definitions(bench_project PRIVATE
  SHBAKE_BENCH_HDRI_DIR="${PROJECT_SOURCE_DIR}/../shared/hdri")

add_executable(bench_color bench_color.cpp bench_util.cpp)
target_include_directories(bench_color PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(bench_color PRIVATE shbake_core shbake_test_warnings shbake_fp)
add_executable(bench_rotation bench_rotation.cpp bench_util.cpp)
target_include_directories(bench_rotation PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(bench_rotation PRIVATE shbake_core shbake_test_warnings shbake_fp)
add_executable(bench_memory bench_memory.cpp bench_util.cpp)
target_include_directories(bench_memory PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(bench_memory PRIVATE shbake_core shbake_test_warnings shbake_fp PkgConfig::OIIO)
target_compile_definitions(bench_memory PRIVATE SHBAKE_BENCH_EXE="$<TARGET_FILE:shbake>")
add_dependencies(bench_memory shbake)
add_executable(bench_irradiance bench_irradiance.cpp bench_util.cpp)
target_include_directories(bench_irradiance PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(bench_irradiance PRIVATE shbake_core shbake_test_warnings shbake_fp)
target_compile_definitions(bench_irradiance PRIVATE
  SHBAKE_BENCH_HDRI_DIR="${PROJECT_SOURCE_DIR}/../shared/hdri"
  SHBAKE_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(bench_tradeoff bench_tradeoff.cpp tradeoff_maps.cpp map_files.cpp cmgen_compare.cpp plot_png.cpp bench_util.cpp)
target_include_directories(bench_tradeoff PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(bench_tradeoff PRIVATE shbake_core shbake_test_warnings shbake_fp PkgConfig::OIIO)
target_compile_definitions(bench_tradeoff PRIVATE
  SHBAKE_BENCH_HDRI_DIR="${PROJECT_SOURCE_DIR}/../shared/hdri"
  SHBAKE_BENCH_EXE="$<TARGET_FILE:shbake>")
add_dependencies(bench_tradeoff shbake)
add_executable(bench_representations bench_representations.cpp map_files.cpp plot_png.cpp bench_util.cpp)
target_include_directories(bench_representations PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(bench_representations PRIVATE shbake_core shbake_test_warnings shbake_fp PkgConfig::OIIO)
target_compile_definitions(bench_representations PRIVATE
  SHBAKE_BENCH_HDRI_DIR="${PROJECT_SOURCE_DIR}/../shared/hdri"
  SHBAKE_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(bench_brdf bench_brdf.cpp bench_util.cpp)
target_include_directories(bench_brdf PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(bench_brdf PRIVATE shbake_core shbake_test_warnings shbake_fp)
add_executable(bench_separable bench_separable.cpp bench_util.cpp)
target_include_directories(bench_separable PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(bench_separable PRIVATE shbake_core shbake_test_warnings shbake_fp)
add_executable(bench_decode bench_decode.cpp bench_util.cpp)
target_include_directories(bench_decode PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(bench_decode PRIVATE shbake_core shbake_test_warnings shbake_fp PkgConfig::OIIO)
target_compile_definitions(bench_decode PRIVATE
  SHBAKE_BENCH_HDRI_DIR="${PROJECT_SOURCE_DIR}/../shared/hdri"
  SHBAKE_BENCH_EXE="$<TARGET_FILE:shbake>")
add_dependencies(bench_decode shbake)
add_executable(bench_kernel bench_kernel.cpp bench_util.cpp)
target_include_directories(bench_kernel PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(bench_kernel PRIVATE shbake_core shbake_test_warnings shbake_fp)
# The shbake side of bench/peers (shbake against cmgen, ducc0 and the streaming read).
add_executable(bench_ducc bench_ducc.cpp bench_util.cpp)
target_include_directories(bench_ducc PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(bench_ducc PRIVATE shbake_core shbake_test_warnings shbake_fp PkgConfig::OIIO)
# Needs the GL renderer of the tests (tests/render/gl_render) and glslangValidator.
if(TARGET gl_render AND SHBAKE_GLSLANG_VALIDATOR)
  add_executable(bench_glossy_shader bench_glossy_shader.cpp bench_util.cpp)
  target_include_directories(bench_glossy_shader PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_link_libraries(bench_glossy_shader PRIVATE shbake_core shbake_test_warnings shbake_fp nlohmann_json::nlohmann_json)
  target_compile_definitions(bench_glossy_shader PRIVATE
    SHBAKE_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SHBAKE_BENCH_GL_RENDER="$<TARGET_FILE:gl_render>"
    SHBAKE_BENCH_GLSLANG="${SHBAKE_GLSLANG_VALIDATOR}")
  add_dependencies(bench_glossy_shader gl_render)
endif()
