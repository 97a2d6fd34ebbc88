# The plugin's end-to-end tests: meshlabserver under xvfb-run, from a private
# MeshLab prefix (see e2e_test.py), against the vtile command line.

find_package(Python3 REQUIRED COMPONENTS Interpreter)
find_program(XVFB_RUN xvfb-run)
find_program(MESHLABSERVER_EXECUTABLE meshlabserver HINTS /usr/bin)
find_program(MESHLAB_EXECUTABLE meshlab HINTS /usr/bin)
if(NOT XVFB_RUN OR NOT MESHLABSERVER_EXECUTABLE OR NOT MESHLAB_EXECUTABLE)
  message(FATAL_ERROR "the MeshLab plugin's tests need xvfb-run (apt-get install xvfb xauth) "
                      "and meshlab, meshlabserver (apt-get install meshlab); "
                      "or configure with -DVTILE_MESHLAB_TESTS=OFF")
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
  --meshlabserver "${MESHLABSERVER_EXECUTABLE}"
  --meshlab "${MESHLAB_EXECUTABLE}"
  --meshlab-common "${MESHLAB_COMMON_LIBRARY}"
  --xvfb-run "${XVFB_RUN}")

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
# xvfb-run -a picks its display number racily.
set_tests_properties(meshlab.prefix ${_tests} PROPERTIES
  LABELS meshlab RESOURCE_LOCK xvfb TIMEOUT 600)
set_tests_properties(${_tests} PROPERTIES
  FIXTURES_REQUIRED meshlab_prefix SKIP_RETURN_CODE 77)
