# ctest EngineOnlyBuild: configures this source tree as a machine without Bullet would
# see it (pkg-config finds nothing), builds the engine tests and runs them. Guards that
# the walk engine and its tests need neither Bullet nor tinyxml2.
#   cmake -DSRC=<source> -DBIN=<build dir> -DGENERATOR=<generator> -P engine_only_build.cmake
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE "${BIN}")
# PKG_CONFIG_LIBDIR (an empty folder) replaces pkg-config's default search path, but
# pkg-config still searches PKG_CONFIG_PATH first, and pkg_check_modules adds
# <prefix>/lib/pkgconfig for every CMAKE_PREFIX_PATH (variable or environment),
# CMAKE_FRAMEWORK_PATH and CMAKE_APPBUNDLE_PATH: drop the first from the environment
# and turn the second off, so neither can lead the nested configure to a Bullet. The
# prefix paths themselves stay, for find_package(Eigen3).
unset(ENV{PKG_CONFIG_PATH})
run(${CMAKE_COMMAND} -E env PKG_CONFIG_LIBDIR=${BIN}/no-pkgconfig
    ${CMAKE_COMMAND} -S "${SRC}" -B "${BIN}" -G "${GENERATOR}" -DCMAKE_BUILD_TYPE=Release
    -DPKG_CONFIG_USE_CMAKE_PREFIX_PATH=OFF)
if(NOT out MATCHES "no simulator")
  message(FATAL_ERROR "the configure step found a simulator where none should be:\n${out}")
endif()
run(${CMAKE_COMMAND} --build "${BIN}")
if(EXISTS "${BIN}/tests/cpp/cpgwalk_tests" OR EXISTS "${BIN}/cpp/sim")
  message(FATAL_ERROR "simulator targets were configured without Bullet")
endif()
run(${CMAKE_COMMAND} -E chdir "${BIN}" ${CMAKE_CTEST_COMMAND} --output-on-failure)
message(STATUS "${out}")
