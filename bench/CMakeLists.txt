# Benchmarks: built with the project, run by hand (never by ctest); see README "Performance".
add_executable(bench_project bench_project.cpp bench_util.cpp)
target_include_directories(bench_project PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(bench_project PRIVATE shbake_core shbake_test_warnings shbake_fp PkgConfig::OIIO)
target_compile_definitions(bench_project PRIVATE
  SHBAKE_BENCH_HDRI_DIR="${PROJECT_SOURCE_DIR}/../shared/hdri")

add_executable(bench_irradiance bench_irradiance.cpp bench_util.cpp)
target_include_directories(bench_irradiance PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(bench_irradiance PRIVATE shbake_core shbake_test_warnings shbake_fp)
target_compile_definitions(bench_irradiance PRIVATE
  SHBAKE_BENCH_HDRI_DIR="${PROJECT_SOURCE_DIR}/../shared/hdri"
  SHBAKE_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
