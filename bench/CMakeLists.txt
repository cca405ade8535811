# Benchmarks: built with the project, run by hand (never by ctest); see README "Performance".
add_executable(bench_project bench_project.cpp bench_util.cpp)
target_include_directories(bench_project PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(bench_project PRIVATE shbake_core shbake_test_warnings shbake_fp PkgConfig::OIIO)
target_compile_definitions(bench_project PRIVATE
  SHBAKE_BENCH_HDRI_DIR="${PROJECT_SOURCE_DIR}/../shared/hdri")

add_executable(bench_brdf bench_brdf.cpp bench_util.cpp)
target_include_directories(bench_brdf PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(bench_brdf PRIVATE shbake_core shbake_test_warnings shbake_fp)
