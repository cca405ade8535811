# The installation (cmake/shbake_install.cmake), run by ctest as `install.staging`:
#   cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DSTAGE=... -P install_test.cmake
# installs the build into STAGE (DESTDIR, prefix /usr/local) and runs the installed tool:
# --version; preview, which encodes PNGs, and project of one of those PNGs, both of which
# need the OpenImageIO module: found through the installed run path, and the run fails
# (exit 4) once the installed module is moved away, so it is not the build tree's; the
# completion scripts are what the installed tool prints; the installed schemas validate the
# tool's output with Python's jsonschema (their "$ref"s into common.schema.json resolved
# within the installed folder); every man page formats with `man -l` when man is installed. Then, when cpack and dpkg-deb are there, the Debian
# package: its files under /usr and a Depends naming OpenEXR, OpenColorIO and OpenImageIO.
cmake_minimum_required(VERSION 3.25)

function(fail message)
  message(FATAL_ERROR "install test: ${message}")
endfunction()

# A program the test needs is missing: skipped with a warning, failed under CI=true (as
# tests/support/tools.h does for the other tests).
function(missing what)
  if("$ENV{CI}" STREQUAL "true")
    fail("${what} (required under CI=true)")
  endif()
  message(WARNING "SKIPPED: ${what}")
endfunction()

# Runs a command; fails the test unless it exits with `code`. Leaves its stdout in `out`.
function(run code out)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr)
  if(NOT rc STREQUAL "${code}")
    string(JOIN " " cmd ${ARGN})
    fail("`${cmd}` exited with ${rc}, expected ${code}\n${stdout}\n${stderr}")
  endif()
  set(${out} "${stdout}" PARENT_SCOPE)
endfunction()

foreach(var BUILD_DIR SOURCE_DIR STAGE)
  if(NOT DEFINED ${var})
    fail("-D${var}=... is required")
  endif()
endforeach()
file(REMOVE_RECURSE "${STAGE}")
set(ENV{DESTDIR} "${STAGE}")
run(0 ignored "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix /usr/local)
unset(ENV{DESTDIR})
set(prefix "${STAGE}/usr/local")
set(tool "${prefix}/bin/shbake")

file(GLOB pages RELATIVE "${SOURCE_DIR}/man" "${SOURCE_DIR}/man/*.1")
file(GLOB schemas RELATIVE "${SOURCE_DIR}/formats" "${SOURCE_DIR}/formats/*.schema.json")
if(NOT pages OR NOT schemas)
  fail("no man pages or no schemas in ${SOURCE_DIR}")
endif()
list(TRANSFORM pages PREPEND share/man/man1/)
list(TRANSFORM schemas PREPEND share/shbake/formats/)
foreach(file bin/shbake lib/shbake/libshbake-oiio.so share/bash-completion/completions/shbake
             share/zsh/site-functions/_shbake share/fish/vendor_completions.d/shbake.fish
             share/doc/shbake/README.md share/doc/shbake/LICENSE share/doc/shbake/docs/guide.md
             ${pages} ${schemas})
  if(NOT EXISTS "${prefix}/${file}")
    fail("${file} was not installed")
  endif()
endforeach()

run(0 version "${tool}" --version)
if(NOT version MATCHES "^shbake [0-9]")
  fail("--version printed '${version}'")
endif()

# The installed tool finds the installed module: a preview writes PNGs, project reads one.
set(work "${STAGE}/work")
run(0 ignored "${tool}" preview "${SOURCE_DIR}/data/sample/studio.exr" -o "${work}" --width 64)
set(png "${work}/latlong_map.png")
if(NOT EXISTS "${png}")
  fail("preview wrote no ${png}")
endif()
run(0 coeffs "${tool}" project "${png}" -o - --lmax 1)
if(NOT coeffs MATCHES "\"coefficients\"")
  fail("project of a PNG printed no coefficients")
endif()

# A user validates with the installed schemas alone: Python's jsonschema, given the folder,
# resolves each schema's "$ref" into common.schema.json by the "$id"s. The document is
# valid, and refused once its layout is a word only common.schema.json could refuse.
find_program(PYTHON3 python3)
set(formats "${prefix}/share/shbake/formats")
set(validate "${SOURCE_DIR}/tests/support/validate_with_jsonschema.py")
if(PYTHON3)
  execute_process(COMMAND "${PYTHON3}" -c "import jsonschema" RESULT_VARIABLE no_jsonschema OUTPUT_QUIET ERROR_QUIET)
endif()
if(NOT PYTHON3 OR no_jsonschema)
  missing("python3 with jsonschema (Debian package python3-jsonschema)")
else()
  file(WRITE "${work}/coeffs.json" "${coeffs}")
  run(0 ignored "${PYTHON3}" "${validate}" "${formats}" sh-coefficients.schema.json "${work}/coeffs.json")
  string(REGEX REPLACE "\"layout\": *\"latlong\"" "\"layout\": \"hexagon\"" bad "${coeffs}")
  if(bad STREQUAL coeffs)
    fail("the coefficients of project name no latlong layout")
  endif()
  file(WRITE "${work}/bad.json" "${bad}")
  run(1 refused "${PYTHON3}" "${validate}" "${formats}" sh-coefficients.schema.json "${work}/bad.json")
  if(NOT refused MATCHES "/source/layout: 'hexagon'")
    fail("jsonschema refused the layout hexagon without naming it: ${refused}")
  endif()
endif()

file(RENAME "${prefix}/lib/shbake/libshbake-oiio.so" "${STAGE}/moved.so")
run(4 ignored "${tool}" project "${png}" -o - --lmax 1)
file(RENAME "${STAGE}/moved.so" "${prefix}/lib/shbake/libshbake-oiio.so")

foreach(pair "bash:bash-completion/completions/shbake" "zsh:zsh/site-functions/_shbake"
             "fish:fish/vendor_completions.d/shbake.fish")
  string(REPLACE ":" ";" pair "${pair}")
  list(GET pair 0 shell)
  list(GET pair 1 file)
  run(0 printed "${tool}" completion ${shell})
  file(READ "${prefix}/share/${file}" installed)
  if(NOT printed STREQUAL installed)
    fail("share/${file} is not what `shbake completion ${shell}` prints")
  endif()
endforeach()

find_program(MAN man)
if(MAN)
  foreach(page IN LISTS pages)
    run(0 text "${MAN}" -l "${prefix}/${page}")
    if(NOT text MATCHES "NAME")
      fail("man -l ${page} printed no NAME section")
    endif()
  endforeach()
else()
  missing("man is not installed (Debian package man-db)")
endif()

get_filename_component(cmake_bin "${CMAKE_COMMAND}" DIRECTORY)
find_program(CPACK cpack HINTS "${cmake_bin}")
find_program(DPKG_DEB dpkg-deb)
find_program(DPKG_SHLIBDEPS dpkg-shlibdeps)
if(NOT CPACK OR NOT DPKG_DEB OR NOT DPKG_SHLIBDEPS)
  missing("the Debian package needs cpack, dpkg-deb and dpkg-shlibdeps (Debian package dpkg-dev)")
  return()
endif()
run(0 ignored "${CPACK}" -G DEB --config "${BUILD_DIR}/CPackConfig.cmake" -B "${STAGE}/deb")
file(GLOB debs "${STAGE}/deb/shbake_*.deb")
list(LENGTH debs count)
if(NOT count EQUAL 1)
  fail("cpack made ${count} .deb files in ${STAGE}/deb")
endif()
run(0 depends "${DPKG_DEB}" -f "${debs}" Depends)
foreach(lib libopenexr libopencolorio libopenimageio)
  if(NOT depends MATCHES "${lib}")
    fail("the package's Depends (${depends}) names no ${lib}")
  endif()
endforeach()
run(0 contents "${DPKG_DEB}" -c "${debs}")
foreach(file usr/bin/shbake usr/lib/shbake/libshbake-oiio.so usr/share/man/man1/shbake.1
             usr/share/zsh/vendor-completions/_shbake usr/share/shbake/formats/sh-coefficients.schema.json
             usr/share/shbake/formats/common.schema.json)
  if(NOT contents MATCHES " \\./${file}\n")
    fail("the package holds no /${file}")
  endif()
endforeach()
