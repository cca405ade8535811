# Target-scoped sanitizers: shbake_sanitize(<target>) applies SHBAKE_SANITIZE if it is set.
function(shbake_sanitize target)
  if(SHBAKE_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=${SHBAKE_SANITIZE} -fno-omit-frame-pointer
                                             -fno-sanitize-recover=all)
    target_link_options(${target} PRIVATE -fsanitize=${SHBAKE_SANITIZE})
  endif()
endfunction()
