// Tiles a mesh with vtile through OpenMesh. Usage: tile_mesh INPUT [PREFIX]
// Writes PREFIX-tiles.ply (the input coloured by tile, with its vtile:tile
// vertex property) and PREFIX-retriangulated.ply (face colours and tiles).
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <vtile/openmesh.hpp>

#include <iostream>
#include <string>

using Mesh = OpenMesh::TriMesh_ArrayKernelT<>;
using IO = OpenMesh::IO::Options;

int main(int argc, char** argv) {
    const std::string input = argc > 1 ? argv[1] : "", prefix = argc > 2 ? argv[2] : "out";
    Mesh mesh;
    if (input.empty() || !OpenMesh::IO::read_mesh(mesh, input)) {
        std::cerr << "usage: tile_mesh INPUT [PREFIX] (INPUT: a mesh OpenMesh can read)\n";
        return 2;
    }
    mesh.request_vertex_colors();  // ask for the tile colours on the input
    vtile::Options options;        // the C API's defaults
    options.seed = 1;
    try {
        const vtile::Result<Mesh> r = vtile::tile(mesh, options);
        const bool written =
            OpenMesh::IO::write_mesh(mesh, prefix + "-tiles.ply", IO::Binary | IO::VertexColor | IO::Custom) &&
            OpenMesh::IO::write_mesh(r.retriangulated, prefix + "-retriangulated.ply", IO::Binary | IO::FaceColor | IO::Custom);
        std::cout << input << ": " << r.tile_count << " tiles, verified: " << (r.stats.verified ? "yes" : "no") << "\n";
        return written ? 0 : 4;
    } catch (const vtile::Error& e) {  // the C status and a message naming the element
        std::cerr << "tile_mesh: " << e.what() << " (" << vt_status_str(e.status()) << ")\n";
        return 3;
    }
}
