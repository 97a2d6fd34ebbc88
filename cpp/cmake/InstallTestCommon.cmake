# What the install tests run with cmake -P (InstallTest.cmake,
# InstallWithoutTests.cmake) share: their arguments' check and the command
# that configures a project the way the outer build was configured.

# FATAL_ERROR naming `script` if one of the variables after it was not
# given with -D.
function(vtile_require_definitions script)
  foreach(v ${ARGN})
    if(NOT DEFINED ${v})
      message(FATAL_ERROR "${script}: -D${v}=... missing")
    endif()
  endforeach()
endfunction()

# Sets `var` to the command that configures the project in `source` into
# `build` as a Release build with the options after them, with the outer
# build's generator (-DGENERATOR) and, unless C_ONLY, its C++ compiler
# (-DCXX_COMPILER).
#
#   vtile_configure_command(<var> <source> <build> [C_ONLY] [<option>...])
function(vtile_configure_command var source build)
  cmake_parse_arguments(PARSE_ARGV 3 arg "C_ONLY" "" "")
  set(command "${CMAKE_COMMAND}" -S "${source}" -B "${build}" -DCMAKE_BUILD_TYPE=Release
      ${arg_UNPARSED_ARGUMENTS})
  if(GENERATOR)
    list(APPEND command -G "${GENERATOR}")
  endif()
  if(NOT arg_C_ONLY AND CXX_COMPILER)
    list(APPEND command "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}")
  endif()
  set(${var} "${command}" PARENT_SCOPE)
endfunction()
