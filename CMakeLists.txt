cmake_minimum_required(VERSION 3.20)
project(cpgwalk VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)  # static libs end up inside the Python module
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

# scikit-build-core defines SKBUILD; plain CMake builds get the tests by default.
if(DEFINED SKBUILD)
  set(_cpgwalk_default_tests OFF)
else()
  set(_cpgwalk_default_tests ON)
endif()
option(CPGWALK_BUILD_TESTS "Build the GoogleTest suite" ${_cpgwalk_default_tests})
option(CPGWALK_BUILD_PYTHON "Build the pybind11 module" ${_cpgwalk_default_tests})
option(CPGWALK_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
if(DEFINED SKBUILD)
  set(CPGWALK_BUILD_PYTHON ON)
endif()

if(CPGWALK_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
# The simulator needs double-precision Bullet (the -float64 libraries, with
# BT_USE_DOUBLE_PRECISION), tinyxml2 (URDF) and toml++'s headers (robot files, used
# header-only); the walk engine and its tests need none of them. Where they are missing,
# CPGWALK_WITH_SIM defaults to OFF and only the engine is built.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(BULLET QUIET IMPORTED_TARGET bullet-float64)
  pkg_check_modules(TINYXML2 QUIET IMPORTED_TARGET tinyxml2)
endif()
find_path(CPGWALK_TOMLPP_INCLUDE_DIR toml++/toml.h)
if(BULLET_FOUND AND TINYXML2_FOUND AND CPGWALK_TOMLPP_INCLUDE_DIR)
  set(_cpgwalk_have_sim_deps ON)
else()
  set(_cpgwalk_have_sim_deps OFF)
endif()
option(CPGWALK_WITH_SIM "Build the Bullet simulator, the apps and the module (needs bullet-float64, tinyxml2, toml++)"
       ${_cpgwalk_have_sim_deps})
if(CPGWALK_WITH_SIM AND NOT _cpgwalk_have_sim_deps)
  message(FATAL_ERROR "CPGWALK_WITH_SIM needs pkg-config modules bullet-float64 and tinyxml2 and the "
                      "toml++ headers (Debian: libbullet-dev libtinyxml2-dev libtomlplusplus-dev); "
                      "set CPGWALK_WITH_SIM=OFF for the engine alone")
endif()
if(NOT CPGWALK_WITH_SIM)
  if(DEFINED SKBUILD)
    message(FATAL_ERROR "the Python module needs the simulator: install libbullet-dev, libtinyxml2-dev and libtomlplusplus-dev")
  endif()
  message(STATUS "cpgwalk: no simulator (CPGWALK_WITH_SIM=OFF): the walk engine and its tests only")
  set(CPGWALK_BUILD_PYTHON OFF)
endif()

# Where the default COMAN model and the robot files live for binaries run from the build tree.
set(CPGWALK_SOURCE_ASSETS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/assets")
set(CPGWALK_SOURCE_ROBOTS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/robots")

# Before any add_subdirectory: cpp/sim/apps registers its own tests with add_test.
if(CPGWALK_BUILD_TESTS)
  enable_testing()
endif()

add_subdirectory(cpp/engine)
if(CPGWALK_WITH_SIM)
  add_subdirectory(cpp/sim)
  add_subdirectory(cpp/sim/apps)
endif()

if(CPGWALK_BUILD_PYTHON)
  add_subdirectory(cpp/bindings)
endif()

if(CPGWALK_BUILD_TESTS)
  add_subdirectory(tests/cpp)
endif()

if(DEFINED SKBUILD)
  # The Python package `cpgwalk` (the source folder python/trainer) is copied by
  # scikit-build-core (pyproject.toml: wheel.force-include); the assets go beside `_core`.
  install(DIRECTORY assets/ DESTINATION cpgwalk/assets)
  # The robot files beside the assets: robots/coman.toml names its URDF as ../assets/...
  install(DIRECTORY robots/ DESTINATION cpgwalk/robots)
endif()
