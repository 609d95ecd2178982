# Runs EXE with the arguments after "--" and checks both its exit code (EXPECT_RC) and
# that its stderr matches EXPECT_REGEX. (PASS_REGULAR_EXPRESSION alone would ignore the
# exit code; WILL_FAIL alone would ignore the message.)
#   cmake -DEXE=... -DEXPECT_RC=2 "-DEXPECT_REGEX=unknown flag" -P expect_exit.cmake -- --bogus
include(${CMAKE_CURRENT_LIST_DIR}/run_args.cmake)
execute_process(COMMAND ${EXE} ${RUN_ARGS}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err
                TIMEOUT 60)
if(NOT "${rc}" STREQUAL "${EXPECT_RC}")
  message(FATAL_ERROR "exit code ${rc}, expected ${EXPECT_RC}\nstdout: ${out}\nstderr: ${err}")
endif()
if(NOT "${err}" MATCHES "${EXPECT_REGEX}")
  message(FATAL_ERROR "stderr does not match '${EXPECT_REGEX}':\n${err}")
endif()
message(STATUS "exit ${rc}: ${err}")
