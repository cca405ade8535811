# Target-scoped sanitizers: shbake_sanitize(<target>) applies SHBAKE_SANITIZE if it is set.
function(shbake_sanitize target)
  if(SHBAKE_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=${SHBAKE_SANITIZE} -fno-omit-frame-pointer
                                             -fno-sanitize-recover=all)
    target_link_options(${target} PRIVATE -fsanitize=${SHBAKE_SANITIZE})
    # GCC 12 reports false -Wmaybe-uninitialized in libstdc++'s <regex> and <functional>
    # once sanitizer instrumentation changes inlining (GCC bug 105562 and relatives).
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
    endif()
  endif()
endfunction()
