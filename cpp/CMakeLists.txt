# vtile's C and C++ side: the Rust static library as an imported CMake target,
# the C API tests, and (later) the OpenMesh adapter and the MeshLab plugin.
#
#   cmake -S cpp -B build/cpp -DCMAKE_BUILD_TYPE=Release
#   cmake --build build/cpp -j2
#   ctest --test-dir build/cpp --output-on-failure
#
# (test.sh at the repository root runs exactly this, after cargo test.)
cmake_minimum_required(VERSION 3.16)
project(vtile LANGUAGES C CXX)

get_filename_component(VTILE_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/.." REALPATH)

option(VTILE_BUILD_TESTS "Build vtile's C and C++ tests" ON)

# ---------------------------------------------------------------------------
# The Rust library (vtile::vtile) and the command line (VTILE_CLI), built by
# cargo; shared with the MeshLab plugin's build.
include("${VTILE_ROOT}/cmake/VtileRust.cmake")

# ---------------------------------------------------------------------------
# The OpenMesh adapter (C++ over the C API) goes here: its library target and,
# in the tests section below, its GoogleTest tests (find_package(GTest),
# gtest_discover_tests). See /work/shared/recipes/meshlab-and-openmesh.md.

# ---------------------------------------------------------------------------
# The MeshLab plugin goes here.

# ---------------------------------------------------------------------------
# Tests.

if(VTILE_BUILD_TESTS)
  enable_testing()

  set(VTILE_WARNINGS -Wall -Wextra -Wpedantic -Werror)
  set(VTILE_SANITIZERS -fsanitize=address,undefined -fno-omit-frame-pointer
      -fno-sanitize-recover=all)

  # The C API test, plain C11 with warnings as errors ...
  add_executable(vt_c_api_test tests/c_api_test.c)
  # ... and the same source under AddressSanitizer and UBSan (the Rust part
  # is not instrumented; the C side and every buffer it hands over are).
  add_executable(vt_c_api_test_asan tests/c_api_test.c)
  target_compile_options(vt_c_api_test_asan PRIVATE ${VTILE_SANITIZERS})
  target_link_options(vt_c_api_test_asan PRIVATE ${VTILE_SANITIZERS})

  # The header on its own, included twice, as C and as C++.
  add_executable(vt_header_c tests/header_twice.c)
  configure_file(tests/header_twice.c "${CMAKE_CURRENT_BINARY_DIR}/header_twice.cpp" COPYONLY)
  add_executable(vt_header_cxx "${CMAKE_CURRENT_BINARY_DIR}/header_twice.cpp")
  set_target_properties(vt_header_cxx PROPERTIES
    CXX_STANDARD 11 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)

  foreach(t vt_c_api_test vt_c_api_test_asan vt_header_c vt_header_cxx)
    target_link_libraries(${t} PRIVATE vtile::vtile)
    target_compile_options(${t} PRIVATE ${VTILE_WARNINGS})
  endforeach()
  foreach(t vt_c_api_test vt_c_api_test_asan vt_header_c)
    set_target_properties(${t} PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  endforeach()

  # One test per section of c_api_test.c, so that a failure shows where.
  foreach(section arguments mesh_errors tiling)
    add_test(NAME c_api.${section} COMMAND vt_c_api_test ${section})
    add_test(NAME c_api_asan.${section} COMMAND vt_c_api_test_asan ${section})
    set_tests_properties(c_api.${section} PROPERTIES LABELS c_api)
    set_tests_properties(c_api_asan.${section} PROPERTIES
      LABELS "c_api;sanitizers"
      ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1;UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
  endforeach()
  add_test(NAME header.c COMMAND vt_header_c)
  add_test(NAME header.cxx COMMAND vt_header_cxx)
  set_tests_properties(header.c header.cxx PROPERTIES LABELS header)

  # The OpenMesh adapter's GoogleTest tests go here.
endif()
