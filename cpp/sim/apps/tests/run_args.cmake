# Shared by the cpgwalk-gait test scripts: the arguments after "--" on the cmake -P
# command line, as a list in RUN_ARGS (add_test passes them through unsplit, so values
# with spaces or semicolon-free regexes need no escaping).
set(RUN_ARGS "")
set(_after_dashes FALSE)
math(EXPR _last "${CMAKE_ARGC} - 1")
foreach(_i RANGE ${_last})
  if(_after_dashes)
    list(APPEND RUN_ARGS "${CMAKE_ARGV${_i}}")
  elseif("${CMAKE_ARGV${_i}}" STREQUAL "--")
    set(_after_dashes TRUE)
  endif()
endforeach()
