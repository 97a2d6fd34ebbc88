# The Rust side of vtile for CMake: builds the static library and the `vtile`
# command line with cargo, and defines
#   vtile::vtile   imported static library with include/vtile.h (the C API)
#   VTILE_CLI      path of the `vtile` executable (for tests that compare with it)
# Include it after setting VTILE_ROOT (the repository root).

# VTILE_PREBUILT_RUST_DIR: a folder holding an already built libvtile.a and
# `vtile` (cargo's target/release); then cargo is not needed. Used to build
# inside a root of another Debian release with the library built outside.
set(VTILE_PREBUILT_RUST_DIR "" CACHE PATH
    "Folder with a prebuilt libvtile.a and vtile (cargo's target/release); empty: build them with cargo")

if(VTILE_PREBUILT_RUST_DIR)
  set(VTILE_STATICLIB "${VTILE_PREBUILT_RUST_DIR}/${CMAKE_STATIC_LIBRARY_PREFIX}vtile${CMAKE_STATIC_LIBRARY_SUFFIX}")
  set(VTILE_CLI "${VTILE_PREBUILT_RUST_DIR}/vtile${CMAKE_EXECUTABLE_SUFFIX}")
  foreach(f "${VTILE_STATICLIB}" "${VTILE_CLI}")
    if(NOT EXISTS "${f}")
      message(FATAL_ERROR "VTILE_PREBUILT_RUST_DIR: ${f} not found "
                          "(cargo build --release --lib --bin vtile first)")
    endif()
  endforeach()
  add_custom_target(vtile_cargo)  # nothing to build
else()
  find_program(CARGO_EXECUTABLE cargo HINTS "$ENV{CARGO_HOME}/bin" "$ENV{HOME}/.cargo/bin")
  if(NOT CARGO_EXECUTABLE)
    message(FATAL_ERROR "cargo not found: install Rust (https://rustup.rs) or set CARGO_EXECUTABLE")
  endif()

  set(VTILE_CARGO_TARGET_DIR "${CMAKE_BINARY_DIR}/cargo"
      CACHE PATH "cargo's --target-dir for the vtile static library")
  set(VTILE_STATICLIB "${VTILE_CARGO_TARGET_DIR}/release/${CMAKE_STATIC_LIBRARY_PREFIX}vtile${CMAKE_STATIC_LIBRARY_SUFFIX}")

  # A custom target is always out of date, so cargo runs on every build and
  # decides itself (incrementally) whether anything changed.
  set(VTILE_CLI "${VTILE_CARGO_TARGET_DIR}/release/vtile${CMAKE_EXECUTABLE_SUFFIX}")
  add_custom_target(vtile_cargo
    COMMAND "${CARGO_EXECUTABLE}" build --release --lib --bin vtile --target-dir "${VTILE_CARGO_TARGET_DIR}"
    WORKING_DIRECTORY "${VTILE_ROOT}"
    BYPRODUCTS "${VTILE_STATICLIB}" "${VTILE_CLI}"
    COMMENT "cargo build --release (libvtile.a and the vtile command line)"
    USES_TERMINAL
    VERBATIM)
endif()

find_package(Threads REQUIRED)

# vtile::vtile: the static library with the C header (include/vtile.h) and
# the system libraries Rust's std needs (`cargo rustc --release -- --print
# native-static-libs`).
add_library(vtile_rust STATIC IMPORTED GLOBAL)
set_target_properties(vtile_rust PROPERTIES
  IMPORTED_LOCATION "${VTILE_STATICLIB}"
  INTERFACE_INCLUDE_DIRECTORIES "${VTILE_ROOT}/include")
set_property(TARGET vtile_rust PROPERTY
  INTERFACE_LINK_LIBRARIES Threads::Threads ${CMAKE_DL_LIBS} m rt util)
add_dependencies(vtile_rust vtile_cargo)
add_library(vtile::vtile ALIAS vtile_rust)

