# ctest's install.example: installs the build into a temporary prefix, builds
# cpp/examples as an outside project that knows only find_package(vtile), and
# runs the example on a generated mesh (and on a shared one when present).
#
#   cmake -DBUILD_DIR=... -DWORK_DIR=... -DEXAMPLE_SOURCE=... -DVTILE_CLI=...
#         [-DCONFIG=...] [-DSHARED_MESH=...] [-DCXX_COMPILER=...] [-DGENERATOR=...]
#         -P InstallTest.cmake
include("${CMAKE_CURRENT_LIST_DIR}/InstallTestCommon.cmake")
vtile_require_definitions(InstallTest.cmake BUILD_DIR WORK_DIR EXAMPLE_SOURCE VTILE_CLI)

set(prefix "${WORK_DIR}/prefix")
set(example_build "${WORK_DIR}/example-build")
set(out "${WORK_DIR}/out")
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${out}")

function(run)
  string(REPLACE ";" " " shown "${ARGN}")
  message(STATUS "install.example: ${shown}")
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "install.example: failed (${rc}): ${shown}")
  endif()
endfunction()

# Only vtile's own component: other parts of the build (a plugin installed
# into the host application's folder) must not be touched by a test.
set(install "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${prefix}" --component vtile)
if(CONFIG)
  list(APPEND install --config "${CONFIG}")
endif()
run(${install})

vtile_configure_command(configure "${EXAMPLE_SOURCE}" "${example_build}"
  "-DCMAKE_PREFIX_PATH=${prefix}")
run(${configure})

# The package must come from the temporary prefix, not from anywhere else.
file(STRINGS "${example_build}/CMakeCache.txt" vtile_dir REGEX "^vtile_DIR:")
string(REGEX REPLACE "^vtile_DIR:[A-Z]+=" "" vtile_dir "${vtile_dir}")
file(REAL_PATH "${prefix}" real_prefix)
file(REAL_PATH "${vtile_dir}" real_vtile_dir)
string(FIND "${real_vtile_dir}" "${real_prefix}/" at)
if(NOT at EQUAL 0)
  message(FATAL_ERROR "install.example: vtile was found at ${vtile_dir}, not in ${prefix}")
endif()

run("${CMAKE_COMMAND}" --build "${example_build}")

# A generated mesh: the vtile command line's built-in demo mesh (genus 3,
# one boundary loop), as it writes it into tiles.ply.
run("${VTILE_CLI}" -o "${out}/demo" --quiet)
set(inputs "${out}/demo/tiles.ply")
if(SHARED_MESH AND EXISTS "${SHARED_MESH}")
  list(APPEND inputs "${SHARED_MESH}")
endif()

set(i 0)
foreach(input IN LISTS inputs)
  run("${example_build}/tile_mesh" "${input}" "${out}/mesh${i}")
  foreach(suffix tiles retriangulated)
    set(file "${out}/mesh${i}-${suffix}.ply")
    if(NOT EXISTS "${file}")
      message(FATAL_ERROR "install.example: ${file} was not written")
    endif()
    file(STRINGS "${file}" header LIMIT_COUNT 40)
    foreach(want "format binary_little_endian" "property int vtile:tile" "property uchar red")
      string(FIND "${header}" "${want}" at)
      if(at EQUAL -1)
        message(FATAL_ERROR "install.example: ${file} has no \"${want}\" in its header:\n${header}")
      endif()
    endforeach()
  endforeach()
  math(EXPR i "${i} + 1")
endforeach()
# The C API alone: find_package(vtile COMPONENTS c) in a C project.
set(c_project "${WORK_DIR}/c-project")
file(WRITE "${c_project}/CMakeLists.txt" [=[
cmake_minimum_required(VERSION 3.16)
project(vtile_c_user LANGUAGES C)
find_package(vtile REQUIRED COMPONENTS c)
if(TARGET vtile::openmesh)
  message(FATAL_ERROR "vtile::openmesh defined though only the c component was asked for")
endif()
add_executable(c_user main.c)
target_link_libraries(c_user PRIVATE vtile::vtile)
]=])
file(WRITE "${c_project}/main.c" [=[
#include <stdio.h>
#include <string.h>
#include "vtile.h"
int main(void) {
    const float p[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    const uint32_t t[] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
    vt_result *r = NULL;
    vt_status s = vt_tile(NULL, p, 4, 0, t, 12, NULL, NULL, &r);
    printf("vtile %s: %s, %u tiles\n", vt_version(), vt_status_str(s), (unsigned)vt_result_tile_count(r));
    vt_result_free(r);
    return s == VT_OK ? 0 : 1;
}
]=])
vtile_configure_command(configure_c "${c_project}" "${c_project}/build" C_ONLY
  "-DCMAKE_PREFIX_PATH=${prefix}")
run(${configure_c})
run("${CMAKE_COMMAND}" --build "${c_project}/build")
run("${c_project}/build/c_user")

message(STATUS "install.example: passed")
