# cpgwalk-gait: gait playback from the command line (no Python).
add_executable(cpgwalk-gait
  gait_playback.cpp
  gait_options.cpp
  schedule.cpp
  gait_run.cpp
  gait_summary.cpp
  json_writer.cpp
  csv_writer.cpp
  atomic_file.cpp
  asset_locator.cpp
  policy_run.cpp
)
target_link_libraries(cpgwalk-gait PRIVATE cpgwalk_sim)
target_compile_options(cpgwalk-gait PRIVATE -Wall -Wextra)

if(DEFINED SKBUILD)
  # Into the environment's scripts directory (<venv>/bin, on PATH). The binary finds
  # the package's installed assets relative to itself (asset_locator.h); no build-tree
  # path is compiled in, since the wheel may be installed anywhere.
  install(TARGETS cpgwalk-gait DESTINATION ${SKBUILD_SCRIPTS_DIR})
else()
  # Build-tree runs fall back to the source assets.
  target_compile_definitions(cpgwalk-gait PRIVATE CPGWALK_DEFAULT_ASSETS_DIR="${CPGWALK_SOURCE_ASSETS_DIR}"
                                                 CPGWALK_DEFAULT_ROBOTS_DIR="${CPGWALK_SOURCE_ROBOTS_DIR}")
endif()

# cpgwalk-footholds: a diagnostic of where a walk's distance comes from (footholds.cpp);
# build tree only, never installed.
if(NOT DEFINED SKBUILD)
  add_executable(cpgwalk-footholds footholds.cpp gait_options.cpp schedule.cpp asset_locator.cpp)
  target_link_libraries(cpgwalk-footholds PRIVATE cpgwalk_sim)
  target_compile_options(cpgwalk-footholds PRIVATE -Wall -Wextra)
  target_compile_definitions(cpgwalk-footholds PRIVATE CPGWALK_DEFAULT_ASSETS_DIR="${CPGWALK_SOURCE_ASSETS_DIR}"
                                                       CPGWALK_DEFAULT_ROBOTS_DIR="${CPGWALK_SOURCE_ROBOTS_DIR}")
endif()

if(CPGWALK_BUILD_TESTS)
  include(${CMAKE_CURRENT_SOURCE_DIR}/tests/gait_tests.cmake)
endif()
