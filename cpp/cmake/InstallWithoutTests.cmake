# ctest's install.without_tests: what a user who only installs the package
# does. Configures cpp/ with -DBUILD_TESTING=OFF while GoogleTest cannot be
# found, builds, installs into a temporary prefix, and checks that no test
# was built and that the package is complete.
#
#   cmake -DSOURCE_DIR=cpp -DWORK_DIR=... -DRUST_DIR=<folder of libvtile.a and vtile>
#         [-DCXX_COMPILER=...] [-DGENERATOR=...] -P InstallWithoutTests.cmake
include("${CMAKE_CURRENT_LIST_DIR}/InstallTestCommon.cmake")
vtile_require_definitions(InstallWithoutTests.cmake SOURCE_DIR WORK_DIR RUST_DIR)

set(build "${WORK_DIR}/build")
set(prefix "${WORK_DIR}/prefix")
file(REMOVE_RECURSE "${WORK_DIR}")

function(run)
  string(REPLACE ";" " " shown "${ARGN}")
  message(STATUS "install.without_tests: ${shown}")
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  message("${out}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "install.without_tests: failed (${rc}): ${shown}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

# The Rust library already built (cargo is not what this test is about).
vtile_configure_command(configure "${SOURCE_DIR}" "${build}"
  -DBUILD_TESTING=OFF -DCMAKE_DISABLE_FIND_PACKAGE_GTest=ON "-DVTILE_PREBUILT_RUST_DIR=${RUST_DIR}")
run(${configure})
run("${CMAKE_COMMAND}" --build "${build}")

# No test target, no test executable, no ctest file.
run("${CMAKE_COMMAND}" --build "${build}" --target help)
foreach(t vt_c_api_test vt_openmesh_test vt_openmesh_test_asan vt_header_c vt_openmesh_example)
  string(FIND "${run_output}" "${t}" at)
  if(NOT at EQUAL -1)
    message(FATAL_ERROR "install.without_tests: target ${t} exists with BUILD_TESTING=OFF")
  endif()
endforeach()
if(EXISTS "${build}/CTestTestfile.cmake")
  message(FATAL_ERROR "install.without_tests: tests were configured with BUILD_TESTING=OFF")
endif()

run("${CMAKE_COMMAND}" --install "${build}" --prefix "${prefix}")
foreach(f include/vtile.h include/vtile/openmesh.hpp bin/vtile)
  if(NOT EXISTS "${prefix}/${f}")
    message(FATAL_ERROR "install.without_tests: ${prefix}/${f} was not installed")
  endif()
endforeach()
file(GLOB_RECURSE config "${prefix}/*/vtileConfig.cmake")
file(GLOB_RECURSE lib "${prefix}/*/libvtile.a")
if(NOT config OR NOT lib)
  message(FATAL_ERROR "install.without_tests: vtileConfig.cmake or libvtile.a not installed")
endif()
message(STATUS "install.without_tests: passed")
