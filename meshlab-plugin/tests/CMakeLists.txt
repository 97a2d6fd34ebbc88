# The plugin's end-to-end tests (see e2e_test.py), against the vtile command
# line: with MeshLab 2020.09 through meshlabserver under xvfb-run, from a
# private MeshLab prefix; with MeshLab 2022.02, which has no meshlabserver,
# through meshlab_runner (built here against that MeshLab's libmeshlab-common).

# missing(WHAT): the tests cannot be built; an error if they were asked for
# (VTILE_MESHLAB_TESTS=ON), else a note and no tests (AUTO).
macro(missing what)
  if(VTILE_MESHLAB_TESTS STREQUAL "ON")
    message(FATAL_ERROR "the MeshLab plugin's tests need ${what}; "
                        "or configure with -DVTILE_MESHLAB_TESTS=OFF")
  endif()
  message(STATUS "The MeshLab plugin's tests are not built: they need ${what}")
  return()
endmacro()

find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  missing("python3")
endif()
find_program(MESHLAB_EXECUTABLE meshlab HINTS /usr/bin)
if(VTILE_MESHLAB_API EQUAL 202202)
  if(NOT MESHLAB_EXECUTABLE)
    missing("meshlab (apt-get install meshlab)")
  endif()
  # vcglib's PLY writer is compiled into whoever uses it (not in libmeshlab-common).
  add_executable(meshlab_runner meshlab_runner.cpp "${_vcglib}/wrap/ply/plylib.cpp")
  set_source_files_properties("${_vcglib}/wrap/ply/plylib.cpp" PROPERTIES COMPILE_OPTIONS -w)
  set_target_properties(meshlab_runner PROPERTIES
    CXX_STANDARD 14 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
  target_link_libraries(meshlab_runner PRIVATE meshlab_common)
  target_compile_options(meshlab_runner PRIVATE -Wall -Wextra
    $<$<BOOL:${VTILE_MESHLAB_WERROR}>:-Werror>)
  target_link_options(meshlab_runner PRIVATE -Wl,--no-undefined)
  set(_frontend --runner "$<TARGET_FILE:meshlab_runner>")
else()
  find_program(XVFB_RUN xvfb-run)
  find_program(MESHLABSERVER_EXECUTABLE meshlabserver HINTS /usr/bin)
  if(NOT XVFB_RUN OR NOT MESHLABSERVER_EXECUTABLE OR NOT MESHLAB_EXECUTABLE)
    missing("xvfb-run (apt-get install xvfb xauth) and meshlab, meshlabserver (apt-get install meshlab)")
  endif()
  set(_frontend --meshlabserver "${MESHLABSERVER_EXECUTABLE}" --xvfb-run "${XVFB_RUN}")
endif()

set(_e2e "${CMAKE_CURRENT_SOURCE_DIR}/e2e_test.py")
set(_work "${CMAKE_CURRENT_BINARY_DIR}/e2e")
set(_args
  --work "${_work}"
  --prefix "${_work}/meshlab-prefix"
  --build-dir "${CMAKE_BINARY_DIR}"
  --cmake "${CMAKE_COMMAND}"
  --cli "${VTILE_CLI}"
  --shared "${VTILE_ROOT}/../shared/meshes"
  --meshlab-version "${MESHLAB_VERSION}"
  ${_frontend}
  --meshlab "${MESHLAB_EXECUTABLE}"
  --meshlab-common "${MESHLAB_COMMON_LIBRARY}")

# The private prefix, with the plugin put there by cmake --install.
add_test(NAME meshlab.prefix COMMAND Python3::Interpreter "${_e2e}" ${_args} prefix)
set_tests_properties(meshlab.prefix PROPERTIES FIXTURES_SETUP meshlab_prefix)

add_test(NAME meshlab.filter_listed COMMAND Python3::Interpreter "${_e2e}" ${_args} dump)
set(_tests meshlab.filter_listed)

# One test per case of e2e_test.py.
execute_process(COMMAND "${Python3_EXECUTABLE}" "${_e2e}" --work "${_work}" --prefix unused list
  OUTPUT_VARIABLE _cases RESULT_VARIABLE _rc OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "e2e_test.py list failed")
endif()
string(REPLACE "\n" ";" _cases "${_cases}")
foreach(c IN LISTS _cases)
  add_test(NAME meshlab.e2e.${c} COMMAND Python3::Interpreter "${_e2e}" ${_args} case ${c})
  list(APPEND _tests meshlab.e2e.${c})
endforeach()
# Re-list the cases when the script changes.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${_e2e}")

# Skipped (77) when a ../shared mesh is absent. One Xvfb at a time:
# xvfb-run -a picks its display number racily (and one runner at a time).
set_tests_properties(meshlab.prefix ${_tests} PROPERTIES
  LABELS meshlab RESOURCE_LOCK xvfb TIMEOUT 600)
set_tests_properties(${_tests} PROPERTIES
  FIXTURES_REQUIRED meshlab_prefix SKIP_RETURN_CODE 77)
