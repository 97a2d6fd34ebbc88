# An outside project using the installed vtile package:
#   cmake -S cpp/examples -B build-example -DCMAKE_PREFIX_PATH=<vtile prefix>
#   cmake --build build-example && build-example/tile_mesh mesh.ply out
cmake_minimum_required(VERSION 3.16)
project(vtile_example LANGUAGES CXX)

find_package(vtile REQUIRED)  # also finds OpenMesh for vtile::openmesh

add_executable(tile_mesh tile_mesh.cpp)
target_link_libraries(tile_mesh PRIVATE vtile::openmesh)
