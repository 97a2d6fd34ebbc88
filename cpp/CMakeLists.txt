# vtile's C and C++ side: the Rust static library as an imported CMake target,
# the C API tests, the OpenMesh adapter (header-only, cpp/include) with its
# GoogleTest tests and example, the installed CMake package, and (later) the
# MeshLab plugin.
#
#   cmake -S cpp -B build/cpp -DCMAKE_BUILD_TYPE=Release
#   cmake --build build/cpp -j2
#   ctest --test-dir build/cpp --output-on-failure
#   cmake --install build/cpp --prefix <prefix>   # then find_package(vtile)
#
# (test.sh at the repository root runs exactly this, after cargo test.) To
# install only, without GoogleTest and without building any test:
#
#   cmake -S cpp -B build/cpp -DBUILD_TESTING=OFF && cmake --build build/cpp
#   cmake --install build/cpp --prefix /usr/local
cmake_minimum_required(VERSION 3.16)
project(vtile LANGUAGES C CXX)

get_filename_component(VTILE_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/.." REALPATH)

# The tests (and their GoogleTest dependency) only when both are ON:
# BUILD_TESTING is CMake's usual switch, VTILE_BUILD_TESTS this project's.
option(BUILD_TESTING "Build the tests" ON)
option(VTILE_BUILD_TESTS "Build vtile's C and C++ tests (needs GoogleTest)" ON)
option(VTILE_BUILD_OPENMESH "Build the OpenMesh adapter, its tests and its example" ON)

# The version, from the generated C header (which a Rust test keeps equal to
# Cargo.toml's).
file(STRINGS "${VTILE_ROOT}/include/vtile.h" _vtile_version_lines
     REGEX "^#define VT_VERSION_(MAJOR|MINOR|PATCH) ")
foreach(part MAJOR MINOR PATCH)
  string(REGEX REPLACE ".*#define VT_VERSION_${part} ([0-9]+).*" "\\1" VTILE_VERSION_${part}
         "${_vtile_version_lines}")
endforeach()
set(VTILE_VERSION "${VTILE_VERSION_MAJOR}.${VTILE_VERSION_MINOR}.${VTILE_VERSION_PATCH}")

# ---------------------------------------------------------------------------
# The Rust library (vtile::vtile) and the command line (VTILE_CLI), built by
# cargo; shared with the MeshLab plugin's build.
include("${VTILE_ROOT}/cmake/VtileRust.cmake")

# ---------------------------------------------------------------------------
# The OpenMesh adapter (C++ over the C API): vtile::openmesh, header-only.
if(VTILE_BUILD_OPENMESH)
  # Debian's OpenMesh (9.0 in Debian 12, 11.0 in Debian 13) ships no version
  # file: no version here; the version is read from its config.h for the log.
  find_package(OpenMesh REQUIRED CONFIG)
  find_file(VTILE_OPENMESH_CONFIG_H OpenMesh/Core/System/config.h
    HINTS ${OPENMESH_INCLUDE_DIRS} ${OpenMesh_INCLUDE_DIRS} /usr/include NO_CACHE)
  if(VTILE_OPENMESH_CONFIG_H)
    file(STRINGS "${VTILE_OPENMESH_CONFIG_H}" _om_version REGEX "^#define OM_VERSION ")
    string(REGEX REPLACE "^#define OM_VERSION (0x[0-9A-Fa-f]+).*" "\\1" _om_version "${_om_version}")
    math(EXPR _om_major "(${_om_version} & 0xf0000) >> 16")
    math(EXPR _om_minor "(${_om_version} & 0x0ff00) >> 8")
    message(STATUS "OpenMesh ${_om_major}.${_om_minor} (${OpenMesh_DIR})")
  endif()
  add_library(vtile_openmesh INTERFACE)
  target_include_directories(vtile_openmesh INTERFACE
    "${CMAKE_CURRENT_SOURCE_DIR}/include")
  target_link_libraries(vtile_openmesh INTERFACE vtile::vtile OpenMeshCore)
  target_compile_features(vtile_openmesh INTERFACE cxx_std_17)
  add_library(vtile::openmesh ALIAS vtile_openmesh)
endif()

# ---------------------------------------------------------------------------
# Installation: the static library, the headers, the `vtile` command line
# and a CMake package (find_package(vtile) gives vtile::vtile and
# vtile::openmesh). vtile::vtile is an imported target (cargo builds it), so
# the package's config file defines the targets itself.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(VTILE_INSTALL_LIBDIR "${CMAKE_INSTALL_LIBDIR}")
set(VTILE_INSTALL_INCLUDEDIR "${CMAKE_INSTALL_INCLUDEDIR}")
set(VTILE_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/vtile")
get_filename_component(VTILE_STATICLIB_NAME "${VTILE_STATICLIB}" NAME)
set(VTILE_SYSTEM_LIBS ${CMAKE_DL_LIBS} m rt util)  # as vtile::vtile in VtileRust.cmake

# Everything in the component "vtile" (the install test installs only that).
install(FILES "${VTILE_STATICLIB}" DESTINATION "${VTILE_INSTALL_LIBDIR}" COMPONENT vtile)
install(FILES "${VTILE_ROOT}/include/vtile.h" DESTINATION "${VTILE_INSTALL_INCLUDEDIR}"
        COMPONENT vtile)
install(PROGRAMS "${VTILE_CLI}" DESTINATION "${CMAKE_INSTALL_BINDIR}" COMPONENT vtile)
install(FILES "${CMAKE_CURRENT_SOURCE_DIR}/include/vtile/c_api.hpp"
              "${CMAKE_CURRENT_SOURCE_DIR}/include/vtile/openmesh.hpp"
        DESTINATION "${VTILE_INSTALL_INCLUDEDIR}/vtile" COMPONENT vtile)
configure_package_config_file(cmake/vtileConfig.cmake.in
  "${CMAKE_CURRENT_BINARY_DIR}/vtileConfig.cmake"
  INSTALL_DESTINATION "${VTILE_INSTALL_CMAKEDIR}")
# 0.x: a minor version may break the API, so only the same minor matches.
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/vtileConfigVersion.cmake"
  VERSION "${VTILE_VERSION}" COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/vtileConfig.cmake"
              "${CMAKE_CURRENT_BINARY_DIR}/vtileConfigVersion.cmake"
        DESTINATION "${VTILE_INSTALL_CMAKEDIR}" COMPONENT vtile)

# ---------------------------------------------------------------------------
# The MeshLab plugin goes here.

# ---------------------------------------------------------------------------
# Tests.

if(VTILE_BUILD_TESTS AND BUILD_TESTING)
  enable_testing()

  set(VTILE_WARNINGS -Wall -Wextra -Wpedantic -Werror)
  # OpenMesh's VectorT has an uninitialising default constructor that its
  # Property.hh copies (PropertyT<T>::push_back); GCC 12 reports that, when
  # inlined at -O2, as maybe-uninitialized in libstdc++'s headers despite
  # SYSTEM includes. Only for the targets that include OpenMesh.
  set(VTILE_OPENMESH_WARNINGS ${VTILE_WARNINGS} -Wno-maybe-uninitialized)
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

  find_package(GTest REQUIRED)
  include(GoogleTest)

  # vtile/c_api.hpp, the C++ helpers shared by the OpenMesh adapter and the
  # MeshLab plugin: as C++14 (the plugin's standard), without OpenMesh,
  # plain and under ASan/UBSan (the deleter frees every result).
  foreach(variant "" _asan)
    set(t vt_c_api_hpp_test${variant})
    add_executable(${t} tests/c_api_hpp_test.cpp)
    target_include_directories(${t} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/include")
    target_link_libraries(${t} PRIVATE vtile::vtile GTest::gtest GTest::gtest_main)
    target_compile_options(${t} PRIVATE ${VTILE_WARNINGS})
    set_target_properties(${t} PROPERTIES CXX_STANDARD 14 CXX_STANDARD_REQUIRED ON
      CXX_EXTENSIONS OFF)
    if(variant STREQUAL "_asan")
      target_compile_options(${t} PRIVATE ${VTILE_SANITIZERS})
      target_link_options(${t} PRIVATE ${VTILE_SANITIZERS})
    endif()
    gtest_discover_tests(${t} TEST_PREFIX c_api_hpp${variant}. DISCOVERY_TIMEOUT 60
      PROPERTIES LABELS c_api_hpp)
  endforeach()

  # The OpenMesh adapter's GoogleTest tests, plain and under ASan/UBSan, one
  # ctest test per GoogleTest test; and the example, built in the tree.
  if(VTILE_BUILD_OPENMESH)
    # The shared test meshes; the tests that need them skip when absent.
    set(VTILE_SHARED_MESHES "${VTILE_ROOT}/../shared/meshes"
        CACHE PATH "Folder of the shared test meshes (../shared/meshes from the repository root)")
    foreach(variant "" _asan)
      set(t vt_openmesh_test${variant})
      add_executable(${t} tests/openmesh_test.cpp)
      target_link_libraries(${t} PRIVATE vtile::openmesh GTest::gtest GTest::gtest_main)
      target_compile_options(${t} PRIVATE ${VTILE_OPENMESH_WARNINGS})
      target_compile_definitions(${t} PRIVATE
        "VTILE_CLI_PATH=\"${VTILE_CLI}\""
        "VTILE_SHARED_MESHES_DIR=\"${VTILE_SHARED_MESHES}\"")
      if(variant STREQUAL "_asan")
        # -O0: with the sanitizers GCC 12 needs about 2 minutes for this file
        # from -O1 up, 40 s at -O0 (the Rust side is optimised anyway).
        target_compile_options(${t} PRIVATE ${VTILE_SANITIZERS} -O0)
        target_link_options(${t} PRIVATE ${VTILE_SANITIZERS})
        set(properties [=[LABELS "openmesh;sanitizers" ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1;UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1"]=])
      else()
        set(properties [=[LABELS openmesh]=])
      endif()
      gtest_discover_tests(${t} TEST_PREFIX openmesh${variant}. DISCOVERY_TIMEOUT 60
        NO_PRETTY_VALUES)  # the parameter is in the name already
      # gtest_discover_tests(PROPERTIES) splits list values ("a;b") in CMake
      # 3.25, so the properties are set by a script ctest runs after it has
      # read the discovered tests (in ${t}_TESTS).
      file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/${t}_properties.cmake"
        "if(${t}_TESTS)\n  set_tests_properties(\${${t}_TESTS} PROPERTIES ${properties})\nendif()\n")
      set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
        "${CMAKE_CURRENT_BINARY_DIR}/${t}_properties.cmake")
    endforeach()

    add_executable(vt_openmesh_example examples/tile_mesh.cpp)
    target_link_libraries(vt_openmesh_example PRIVATE vtile::openmesh)
    target_compile_options(vt_openmesh_example PRIVATE ${VTILE_OPENMESH_WARNINGS})

    # Install into a temporary prefix, build cpp/examples against it as an
    # outside project (find_package(vtile) only), run it.
    add_test(NAME install.example COMMAND "${CMAKE_COMMAND}"
      "-DBUILD_DIR=${CMAKE_BINARY_DIR}" "-DCONFIG=$<CONFIG>"
      "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-test"
      "-DEXAMPLE_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/examples"
      "-DVTILE_CLI=${VTILE_CLI}"
      "-DSHARED_MESH=${VTILE_SHARED_MESHES}/gc_cat_head.obj"
      "-DCXX_COMPILER=${CMAKE_CXX_COMPILER}"
      "-DGENERATOR=${CMAKE_GENERATOR}"
      -P "${CMAKE_CURRENT_SOURCE_DIR}/cmake/InstallTest.cmake")
    set_tests_properties(install.example PROPERTIES LABELS install TIMEOUT 600)

    # A user's install: configure with -DBUILD_TESTING=OFF and GoogleTest
    # made unfindable, build, install; no test may be built.
    get_filename_component(_vtile_rust_dir "${VTILE_STATICLIB}" DIRECTORY)
    add_test(NAME install.without_tests COMMAND "${CMAKE_COMMAND}"
      "-DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}"
      "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-without-tests"
      "-DRUST_DIR=${_vtile_rust_dir}"
      "-DCXX_COMPILER=${CMAKE_CXX_COMPILER}"
      "-DGENERATOR=${CMAKE_GENERATOR}"
      -P "${CMAKE_CURRENT_SOURCE_DIR}/cmake/InstallWithoutTests.cmake")
    set_tests_properties(install.without_tests PROPERTIES LABELS install TIMEOUT 600)
  endif()
endif()
