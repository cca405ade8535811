# Installation and the Debian package. `cmake --install BUILD [--prefix P]` puts under P
# (default /usr/local; DESTDIR is honoured):
#   bin/shbake                                 run path $ORIGIN/../lib/shbake
#   lib/shbake/libshbake-oiio.so               the OpenImageIO module (src/CMakeLists.txt)
#   share/man/man1/shbake*.1                   every page of man/
#   share/bash-completion/completions/shbake   completion scripts, written at build time by
#   share/zsh/vendor-completions/_shbake         `shbake completion bash|zsh|fish`; zsh's goes
#     (site-functions unless P is /usr)          where Debian's zsh looks for it
#   share/fish/vendor_completions.d/shbake.fish
#   share/shbake/formats/*.schema.json         the JSON schemas of every document shbake
#                                              reads or writes, and common.schema.json, the
#                                              records they share
#   share/doc/shbake/                          README.md, LICENSE, docs/ and formats/*.md
# `cpack -G DEB` in the build folder packs the same files under /usr into
# shbake_VERSION_ARCH.deb; its Depends come from dpkg-shlibdeps (package dpkg-dev).
# tests/install_test.cmake checks both.

# Completion scripts, regenerated whenever the executable changes.
set(SHBAKE_COMPLETION_DIR "${CMAKE_BINARY_DIR}/completions")
set(shbake_completion_files)
foreach(shell_file IN ITEMS "bash:shbake.bash" "zsh:_shbake" "fish:shbake.fish")
  string(REPLACE ":" ";" pair "${shell_file}")
  list(GET pair 0 shell)
  list(GET pair 1 file)
  add_custom_command(
    OUTPUT "${SHBAKE_COMPLETION_DIR}/${file}"
    COMMAND "${CMAKE_COMMAND}" -E make_directory "${SHBAKE_COMPLETION_DIR}"
    COMMAND shbake completion ${shell} > "${SHBAKE_COMPLETION_DIR}/${file}"
    DEPENDS shbake
    COMMENT "Writing the ${shell} completion script"
    VERBATIM)
  list(APPEND shbake_completion_files "${SHBAKE_COMPLETION_DIR}/${file}")
endforeach()
add_custom_target(shbake_completions ALL DEPENDS ${shbake_completion_files})

install(FILES "${SHBAKE_COMPLETION_DIR}/shbake.bash"
        DESTINATION share/bash-completion/completions RENAME shbake)
install(FILES "${SHBAKE_COMPLETION_DIR}/shbake.fish" DESTINATION share/fish/vendor_completions.d)
# zsh's own functions path holds /usr/local/share/zsh/site-functions, Debian adds
# /usr/share/zsh/vendor-completions for packages: decided when installing, since cpack
# installs to a staging folder ending in /usr.
install(CODE "
  if(CMAKE_INSTALL_PREFIX MATCHES \"(^|/)usr$\")
    set(shbake_zsh_dir vendor-completions)
  else()
    set(shbake_zsh_dir site-functions)
  endif()
  file(INSTALL \"${SHBAKE_COMPLETION_DIR}/_shbake\"
       DESTINATION \"\${CMAKE_INSTALL_PREFIX}/share/zsh/\${shbake_zsh_dir}\")
")

install(DIRECTORY "${PROJECT_SOURCE_DIR}/man/" DESTINATION share/man/man1
        FILES_MATCHING PATTERN "*.1")
install(DIRECTORY "${PROJECT_SOURCE_DIR}/formats/" DESTINATION share/shbake/formats
        FILES_MATCHING PATTERN "*.schema.json")
install(FILES "${PROJECT_SOURCE_DIR}/README.md" "${PROJECT_SOURCE_DIR}/LICENSE"
        DESTINATION share/doc/shbake)
install(DIRECTORY "${PROJECT_SOURCE_DIR}/docs/" DESTINATION share/doc/shbake/docs
        FILES_MATCHING PATTERN "*.md")
install(DIRECTORY "${PROJECT_SOURCE_DIR}/formats/" DESTINATION share/doc/shbake/formats
        FILES_MATCHING PATTERN "*.md")

set(SHBAKE_PACKAGE_MAINTAINER "The shbake authors" CACHE STRING
    "The Maintainer field of the Debian package")
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME shbake)
set(CPACK_PACKAGE_VENDOR "The shbake authors")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_RESOURCE_FILE_LICENSE "${PROJECT_SOURCE_DIR}/LICENSE")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${SHBAKE_PACKAGE_MAINTAINER}")
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_STRIP_FILES ON)  # no debug information: 1.3 MB rather than 31 MB from a RelWithDebInfo build
# Depends from the libraries the executable and the module link (OpenEXR, OpenColorIO,
# OpenImageIO, the C++ runtime), with the versions this system's packages give.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
include(CPack)
