# vtile's MeshLab filter plugin, for the MeshLab that Debian installs with apt:
# 2020.09 (Debian 12) or 2022.02 (Debian 13). One source; the plugin interface
# is chosen at configure time from the MeshLab headers found (meshlab_compat.h).
#
#   cmake -S meshlab-plugin -B build/meshlab && cmake --build build/meshlab -j2
#   sudo cmake --install build/meshlab      # into /usr/lib/<arch>/meshlab/plugins
#   ctest --test-dir build/meshlab --output-on-failure
#
# The MeshLab headers come from the distribution's own source package of the
# installed meshlab, fetched at configure time by fetch-meshlab-source.sh into
# the build folder (or point MESHLAB_SOURCE_DIR at an extracted tree).
cmake_minimum_required(VERSION 3.16)
project(vtile_meshlab LANGUAGES C CXX)

get_filename_component(VTILE_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/.." REALPATH)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Installing puts the plugin where the system's MeshLab looks: under /usr.
if(CMAKE_INSTALL_PREFIX_INITIALIZED_TO_DEFAULT)
  set(CMAKE_INSTALL_PREFIX /usr CACHE PATH "Install prefix (MeshLab's own)" FORCE)
endif()

# The end-to-end tests need more than the plugin (Python, and xvfb-run with
# meshlabserver for MeshLab 2020.09): AUTO builds them when those are
# installed, so that installing the plugin never needs them.
option(BUILD_TESTING "Build the tests" ON)
set(VTILE_MESHLAB_TESTS AUTO CACHE STRING
    "Build the plugin's end-to-end tests: ON, OFF, or AUTO (when the tools they need are installed)")
set_property(CACHE VTILE_MESHLAB_TESTS PROPERTY STRINGS ON OFF AUTO)
option(VTILE_MESHLAB_WERROR "Treat warnings in the plugin's own code as errors" ON)

# ---------------------------------------------------------------------------
# The installed MeshLab: libmeshlab-common.so and the matching headers.

if(NOT CMAKE_LIBRARY_ARCHITECTURE)
  set(CMAKE_LIBRARY_ARCHITECTURE x86_64-linux-gnu)
endif()
find_library(MESHLAB_COMMON_LIBRARY meshlab-common
  HINTS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/meshlab /usr/lib/meshlab
  DOC "MeshLab's libmeshlab-common.so (Debian package meshlab)")
if(NOT MESHLAB_COMMON_LIBRARY)
  message(FATAL_ERROR "libmeshlab-common.so not found: install MeshLab (apt-get install meshlab) "
                      "or set MESHLAB_COMMON_LIBRARY")
endif()
get_filename_component(MESHLAB_LIB_DIR "${MESHLAB_COMMON_LIBRARY}" DIRECTORY)

set(MESHLAB_SOURCE_DIR "" CACHE PATH
    "An extracted MeshLab 2020.09 or 2022.02 source tree (with src/common); empty: fetch the installed meshlab's Debian source package into the build folder")
if(MESHLAB_SOURCE_DIR)
  set(_meshlab_src "${MESHLAB_SOURCE_DIR}")
else()
  set(_meshlab_src "${CMAKE_BINARY_DIR}/meshlab-source/meshlab")
  if(NOT EXISTS "${_meshlab_src}/.vtile-extracted")
    execute_process(
      COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/fetch-meshlab-source.sh" "${CMAKE_BINARY_DIR}/meshlab-source"
      RESULT_VARIABLE _fetch_rc)
    if(NOT _fetch_rc EQUAL 0)
      message(FATAL_ERROR "fetching MeshLab's source failed (${_fetch_rc}); see above, "
                          "or set MESHLAB_SOURCE_DIR to an extracted MeshLab source tree")
    endif()
  endif()
endif()
# The plugin interface, from the headers: MeshLab 2022.02 has FilterPlugin in
# src/common/plugins/interfaces/ and vcglib in src/; 2020.09 has
# MeshFilterInterface in src/common/interfaces.h and vcglib at the top.
if(EXISTS "${_meshlab_src}/src/common/plugins/interfaces/filter_plugin.h"
   AND EXISTS "${_meshlab_src}/src/vcglib/vcg")
  set(VTILE_MESHLAB_API 202202)
  set(_vcglib "${_meshlab_src}/src/vcglib")
  # Plugins load only if built for the same version as libmeshlab-common
  # (MESHLAB_VERSION, from the tree's ML_VERSION file).
  if(NOT EXISTS "${_meshlab_src}/ML_VERSION")
    message(FATAL_ERROR "${_meshlab_src}/ML_VERSION not found: MeshLab 2022.02's plugins need "
                        "the version they are built for")
  endif()
  file(STRINGS "${_meshlab_src}/ML_VERSION" MESHLAB_VERSION LIMIT_COUNT 1)
  string(STRIP "${MESHLAB_VERSION}" MESHLAB_VERSION)
elseif(EXISTS "${_meshlab_src}/src/common/interfaces.h" AND EXISTS "${_meshlab_src}/vcglib/vcg")
  set(VTILE_MESHLAB_API 202009)
  set(_vcglib "${_meshlab_src}/vcglib")
  set(MESHLAB_VERSION 2020.09)
else()
  message(FATAL_ERROR "${_meshlab_src} is not a MeshLab 2020.09 or 2022.02 source tree "
                      "(no src/common/interfaces.h and vcglib/, nor "
                      "src/common/plugins/interfaces/filter_plugin.h and src/vcglib/)")
endif()
message(STATUS "MeshLab ${MESHLAB_VERSION} headers (plugin interface ${VTILE_MESHLAB_API}): "
               "${_meshlab_src}; library: ${MESHLAB_COMMON_LIBRARY}")

find_package(Qt5 REQUIRED COMPONENTS Core Gui Widgets OpenGL Xml)
find_package(GLEW REQUIRED)
find_package(OpenGL REQUIRED)
find_package(Eigen3 REQUIRED CONFIG)

# MeshLab's common library as an imported target. Debian's file has no
# soname: link it by name, as MeshLab's own plugins do.
add_library(meshlab_common SHARED IMPORTED)
set_target_properties(meshlab_common PROPERTIES
  IMPORTED_LOCATION "${MESHLAB_COMMON_LIBRARY}"
  IMPORTED_NO_SONAME TRUE)
# MeshLab's and vcglib's headers are not ours: include them as system headers
# so that their warnings do not drown ours. MESHLAB_SCALAR must be float, as
# in Debian's build (with double the plugin loads, then crashes).
target_include_directories(meshlab_common SYSTEM INTERFACE
  "${_meshlab_src}/src" "${_vcglib}")
target_compile_definitions(meshlab_common INTERFACE MESHLAB_SCALAR=float
  MESHLAB_VERSION=${MESHLAB_VERSION} VTILE_MESHLAB_API=${VTILE_MESHLAB_API})
target_link_libraries(meshlab_common INTERFACE
  Qt5::Core Qt5::Gui Qt5::Widgets Qt5::OpenGL Qt5::Xml
  GLEW::GLEW OpenGL::GL Eigen3::Eigen)

# ---------------------------------------------------------------------------
# vtile itself (the Rust library behind include/vtile.h) and its command line.
include("${VTILE_ROOT}/cmake/VtileRust.cmake")

# ---------------------------------------------------------------------------
# The plugin.

set(CMAKE_AUTOMOC ON)
add_library(filter_vtile MODULE
  filter_vtile.cpp filter_vtile.h
  meshlab_tiling.cpp meshlab_tiling.h
  meshlab_compat.h)
set_target_properties(filter_vtile PROPERTIES
  CXX_STANDARD 14 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# vtile/c_api.hpp (the C API's C++ helpers shared with the OpenMesh adapter;
# no OpenMesh here).
target_include_directories(filter_vtile PRIVATE "${VTILE_ROOT}/cpp/include")
target_link_libraries(filter_vtile PRIVATE meshlab_common vtile::vtile)
target_compile_options(filter_vtile PRIVATE -Wall -Wextra -Wpedantic
  $<$<BOOL:${VTILE_MESHLAB_WERROR}>:-Werror>)
# Every symbol resolved at link time; the Rust library's symbols kept inside
# the plugin, so that they can clash with nothing else MeshLab loads.
target_link_options(filter_vtile PRIVATE -Wl,--no-undefined -Wl,--exclude-libs,ALL)

set(VTILE_MESHLAB_PLUGIN_DIR "lib/${CMAKE_LIBRARY_ARCHITECTURE}/meshlab/plugins" CACHE STRING
    "Where the plugin is installed, under CMAKE_INSTALL_PREFIX (MeshLab reads <exe>/../${VTILE_MESHLAB_PLUGIN_DIR})")
install(TARGETS filter_vtile LIBRARY DESTINATION "${VTILE_MESHLAB_PLUGIN_DIR}")

# ---------------------------------------------------------------------------
# End-to-end tests: meshlabserver under xvfb-run, from a private copy of
# MeshLab that loads this build of the plugin.

if(BUILD_TESTING AND NOT VTILE_MESHLAB_TESTS STREQUAL "OFF")
  enable_testing()
  add_subdirectory(tests)
endif()
