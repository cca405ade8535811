# libFuzzer targets (the fuzz preset: Clang 14, ASan+UBSan, -fsanitize=fuzzer).
#
# Each target is two ctest tests:
#   fuzz.<target>.regressions  runs every input in regressions/<target>/ once (inputs that
#                              once crashed or hung; each must now pass),
#   fuzz.<target>              fuzzes for SHBAKE_FUZZ_SECONDS from the committed seeds in
#                              corpus/<target>/, writing what it finds to the build folder.
# A crash leaves crash-*/timeout-* files in the build's fuzz/ folder: minimise it
# (`fuzz_x -minimize_crash=1 FILE`), fix the defect and commit the input to regressions/.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SHBAKE_BUILD_FUZZ needs Clang (cmake --preset fuzz)")
endif()

foreach(name fuzz_image fuzz_json fuzz_options)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE shbake_core shbake_warnings shbake_fp)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined
                                         -fno-sanitize-recover=all)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)

  set(seeds "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}")
  set(found "${CMAKE_CURRENT_BINARY_DIR}/found/${name}")
  file(MAKE_DIRECTORY "${found}")
  file(GLOB regressions "${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name}/*")
  if(regressions)
    add_test(NAME fuzz.${name}.regressions COMMAND ${name} ${regressions})
  endif()
  # -timeout: an input taking 10 s is a hang; -rss_limit_mb: the machine's budget for one
  # target (inputs are limited to 64 Kpixel images, so real use stays far below it);
  # -malloc_limit_mb: a single allocation of 512 MiB is a defect (a size taken from the
  # file unchecked) and fails at once with its stack, where the RSS limit would only stop
  # the run after the memory was touched.
  add_test(NAME fuzz.${name}
           COMMAND ${name} -max_total_time=${SHBAKE_FUZZ_SECONDS} -timeout=10
                   -rss_limit_mb=2048 -malloc_limit_mb=512 -print_final_stats=1
                   "${found}" "${seeds}"
           WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
  set_tests_properties(fuzz.${name} PROPERTIES ENVIRONMENT "OCIO=")
endforeach()
