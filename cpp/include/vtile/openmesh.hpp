// vtile for OpenMesh: tiles an OpenMesh triangle mesh into Voronoi tiles and
// gives back the Delaunay base mesh and the retriangulated mesh as OpenMesh
// meshes.
//
// SPDX-License-Identifier: MIT
//
// Header-only; link the CMake target vtile::openmesh (find_package(vtile)).
// Requires C++17 and OpenMesh (tested with 9.0, Debian 12, and 11.0, Debian
// 13). No geometry is computed here: the adapter converts OpenMesh meshes to
// and from the C API (vtile.h), which does all the work.
//
//     Mesh mesh;                          // any OpenMesh::TriMesh_ArrayKernelT<Traits>
//     OpenMesh::IO::read_mesh(mesh, "in.ply");
//     mesh.request_vertex_colors();       // optional: colour the input by tile
//     vtile::Result<Mesh> r = vtile::tile(mesh, vtile::Options{});
//     // mesh now has OpenMesh::VProp<int>(mesh, "vtile:tile");
//     // r.retriangulated, r.base are Meshes; r.stats are the run statistics.
//
//     vtile::Options o;
//     o.remesh_level = 3;                 // also parametrize and remesh
//     r = vtile::tile(mesh, o);
//     // r.remesh: the base mesh subdivided 3 times, on the surface; mesh and
//     // r.remesh have VProp<int> "vtile:base_face", VProp<Vec2d> "vtile:base_uv".
//
// Errors are thrown as vtile::Error (a std::runtime_error) with the C status
// (vt_status) and the message naming the offending element.
#ifndef VTILE_OPENMESH_HPP
#define VTILE_OPENMESH_HPP

// OpenMesh wants its IO header before any mesh kernel header; including it
// first here keeps that order whatever the includer does next.
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyConnectivity.hh>
#include <OpenMesh/Core/Utils/PropertyManager.hh>
#include <OpenMesh/Core/Utils/vector_traits.hh>

#include <vtile/c_api.hpp>  // vtile::Error, ResultPtr, fetch, Progress, no_tile_color

#include <array>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace vtile {

/// Which tiling algorithm runs (vt_method).
enum class Method : int {
    /// The paper's vertex-based tiling.
    Vertex = VT_METHOD_VERTEX,
    /// The face-based tiling of Eck et al. (the paper's baseline): tiles are
    /// sets of faces. It can fail (vtile::Error with VT_ERR_METHOD_FAILED).
    Face = VT_METHOD_FACE,
};

/// Options of vtile::tile: the fields and defaults of the C vt_options.
struct Options {
    /// Add farthest-point seeds until at least this many tiles exist; 0 gives
    /// as few tiles as the conditions allow. Default: 0.
    std::uint32_t target_tiles = 0;
    /// Seed of the random generator; the same seed gives the same result on
    /// every run and machine. Default: 0.
    std::uint64_t seed = 0;
    /// Two adjacent cuts of a tile must together be longer than this fraction
    /// of the tile's perimeter; 0 disables the condition; must lie in [0, 1).
    /// Default: 0.1.
    double cut_ratio = 0.1;
    /// The algorithm. Default: Method::Vertex.
    Method method = Method::Vertex;
    /// Called now and then with the fraction done (0 to 1) and the stage's
    /// name, for long runs. An exception it throws stops nothing but is
    /// rethrown by vtile::tile once the C call has returned. Default: none.
    std::function<void(float fraction, const char* stage)> progress;
    /// Also parametrize the input over the base mesh and remesh it with
    /// subdivision connectivity (vt_remesh_new, Method::Vertex only): the base
    /// mesh subdivided 1-to-4 this many times into Result::remesh, every
    /// vertex on the input surface (Eck et al. 1995). 0: neither. Default: 0.
    std::uint32_t remesh_level = 0;
    /// A remesh that would need more than this many bytes is refused with
    /// VT_ERR_TOO_LARGE before anything is allocated. Default: 4 GiB (the C
    /// default, vt_remesh_options_default()).
    std::uint64_t remesh_max_bytes = vt_remesh_options_default().max_bytes;
    /// Compute Result::remesh_measures' distances, stretch and angles (the
    /// count of flipped parameter triangles is always there). Default: true.
    bool remesh_measure = true;
};

/// Statistics of the run (vt_run_stats: tiles, restarts, seeds added for
/// each condition, verified, timings).
using RunStats = vt_run_stats;
/// Statistics of one tile (vt_tile_stats).
using TileStats = vt_tile_stats;
/// Quality of a remesh (vt_remesh_measures: flipped parameter triangles,
/// distances relative to the bounding-box diagonal, L2 stretch, angles, time).
using RemeshMeasures = vt_remesh_measures;

/// Names of the OpenMesh properties vtile::tile writes. The int ones are
/// persistent, so OpenMesh::IO writes them with IO::Options::Custom.
namespace property {
/// Input mesh, OpenMesh::VProp<int>: the tile of each vertex; -1 for a vertex
/// in no face, and for every vertex with Method::Face (whose tiles are sets
/// of faces). Input mesh, OpenMesh::FProp<int>: the tile of each face; with
/// Method::Vertex -1 for a face split between tiles (the retriangulated mesh
/// has its pieces). Retriangulated mesh, OpenMesh::FProp<int>: the tile of
/// each face.
inline constexpr const char* tile = "vtile:tile";
/// Base mesh, OpenMesh::VProp<OpenMesh::VertexHandle>: the seed of the tile,
/// a vertex of the input (Method::Vertex).
inline constexpr const char* seed = "vtile:seed";
/// Base mesh, OpenMesh::VProp<OpenMesh::FaceHandle>: the seed of the tile,
/// a face of the input (Method::Face).
inline constexpr const char* seed_face = "vtile:seed_face";
/// OpenMesh::FProp<OpenMesh::FaceHandle>. Retriangulated mesh: the input
/// face the face lies in. Base mesh: the input face that holds the triple
/// point (Method::Vertex).
inline constexpr const char* source = "vtile:source";
/// Base mesh, OpenMesh::FProp<OpenMesh::VertexHandle>: the input vertex that
/// is the triple point (Method::Face).
inline constexpr const char* source_vertex = "vtile:source_vertex";
/// With Options::remesh_level > 0, on the input mesh's and the remesh's
/// vertices, OpenMesh::VProp<int>: the base triangle (a face of
/// Result::base) the vertex lies in; -1 for an input vertex in no face.
/// Persistent.
inline constexpr const char* base_face = "vtile:base_face";
/// With Options::remesh_level > 0, on the input mesh's and the remesh's
/// vertices, OpenMesh::VProp<OpenMesh::Vec2d>: (u, v), the place of the
/// vertex in its base triangle (B0, B1, B2) of Result::base: the point
/// (1 - u - v) B0 + u B1 + v B2. Doubles, as the C API gives them; (0, 0)
/// for an input vertex in no face. Together with base_face on the input it
/// is the parametrization: continuous across base edges and vertices,
/// fold-free.
inline constexpr const char* base_uv = "vtile:base_uv";
}  // namespace property

/// The output of vtile::tile. The tile of every input vertex and face is not
/// in here but in the input mesh, as OpenMesh::VProp<int> and
/// OpenMesh::FProp<int> named vtile::property::tile.
template <class Mesh>
struct Result {
    /// The input split along the tile borders (with Method::Face, whose tiles
    /// are sets of faces, the input's triangles unchanged). Its first
    /// vertices are the input's, with the same handles and unmoved
    /// positions; the new ones (edge midpoints, face centroids) follow.
    /// Faces carry FProp<int> property::tile, FProp<FaceHandle>
    /// property::source and face colours (the tile's colour).
    Mesh retriangulated;
    /// The Delaunay base mesh: vertex i is tile i, placed at its seed (a
    /// vertex with Method::Vertex, a face's centroid with Method::Face), with
    /// vertex colours and VProp<VertexHandle> property::seed (Method::Vertex)
    /// or VProp<FaceHandle> property::seed_face (Method::Face); faces carry
    /// FProp<FaceHandle> property::source (Method::Vertex) or
    /// FProp<VertexHandle> property::source_vertex (Method::Face).
    Mesh base;
    /// With Options::remesh_level = j > 0: the remesh with subdivision
    /// connectivity, F_base * 4^j triangles (4^j per base triangle, in base
    /// triangle order: face f lies in base face f / 4^j, oriented like it),
    /// with the input's topology, every vertex on an input triangle; the base
    /// vertices first, at the seeds, then the points inside base edges, then
    /// those inside base triangles. Vertices carry property::base_face and
    /// property::base_uv. Empty when remesh_level is 0.
    Mesh remesh;
    /// The remesh's measures (zero when remesh_level is 0).
    RemeshMeasures remesh_measures{};
    /// Number of tiles.
    std::size_t tile_count = 0;
    /// Display colour of each tile (red, green, blue); adjacent tiles differ.
    std::vector<std::array<std::uint8_t, 3>> tile_colors;
    /// Statistics of each tile.
    std::vector<TileStats> tile_stats;
    /// Statistics of the run; stats.verified is 1 when vtile's verifier
    /// accepted the result.
    RunStats stats{};
};

/// An OpenMesh colour of any vector type (Vec3uc, Vec4f, ...) from 8-bit RGB
/// such as Result::tile_colors: floating-point channels are scaled to [0, 1],
/// alpha is opaque. vtile::tile colours meshes with it.
template <class Color>
Color to_color(const std::array<std::uint8_t, 3>& rgb) {
    using S = typename OpenMesh::vector_traits<Color>::value_type;
    Color c;
    for (std::size_t k = 0; k < OpenMesh::vector_traits<Color>::size_; ++k) {
        const unsigned v = k < 3 ? rgb[k] : 255u;
        if constexpr (std::is_floating_point_v<S>) {
            c[k] = static_cast<S>(v) / static_cast<S>(255);
        } else {
            c[k] = static_cast<S>(v);
        }
    }
    return c;
}

namespace detail {

template <class Vec>
using scalar_t = typename OpenMesh::vector_traits<Vec>::value_type;

template <class Point>
Point to_point(const double* xyz) {
    using S = scalar_t<Point>;
    Point p;
    for (std::size_t k = 0; k < OpenMesh::vector_traits<Point>::size_; ++k) {
        p[k] = k < 3 ? static_cast<S>(xyz[k]) : S(0);
    }
    return p;
}

// The input's triangles as C indices, or Error naming the first face that
// is not a triangle; Error also for deleted elements (their handles would
// not match the indices).
template <class Mesh>
std::vector<std::uint32_t> input_triangles(const Mesh& mesh) {
    const std::string who = "vtile::tile: ";
    if (mesh.has_vertex_status() || mesh.has_face_status()) {
        std::size_t deleted_v = 0, deleted_f = 0;
        int first_v = -1, first_f = -1;
        if (mesh.has_vertex_status()) {
            for (std::size_t i = 0; i < mesh.n_vertices(); ++i) {
                const OpenMesh::VertexHandle v(static_cast<int>(i));
                if (mesh.status(v).deleted() && deleted_v++ == 0) first_v = v.idx();
            }
        }
        if (mesh.has_face_status()) {
            for (std::size_t i = 0; i < mesh.n_faces(); ++i) {
                const OpenMesh::FaceHandle f(static_cast<int>(i));
                if (mesh.status(f).deleted() && deleted_f++ == 0) first_f = f.idx();
            }
        }
        if (deleted_v > 0 || deleted_f > 0) {
            const std::string what =
                deleted_v > 0 ? "vertex " + std::to_string(first_v) : "face " + std::to_string(first_f);
            throw Error(VT_ERR_INVALID_ARGUMENT,
                        who + "invalid mesh: " + what + " is marked deleted (" +
                            std::to_string(deleted_v) + " deleted vertices, " +
                            std::to_string(deleted_f) +
                            " deleted faces); call garbage_collection() first");
        }
    }
    std::vector<std::uint32_t> indices;
    indices.reserve(3 * mesh.n_faces());
    std::size_t bad = 0;
    int first_bad = -1;
    std::size_t first_bad_corners = 0;
    for (std::size_t i = 0; i < mesh.n_faces(); ++i) {
        const OpenMesh::FaceHandle f(static_cast<int>(i));
        std::array<std::uint32_t, 3> corner{};
        std::size_t corners = 0;
        for (auto fv = mesh.cfv_iter(f); fv.is_valid(); ++fv, ++corners) {
            if (corners < 3) corner[corners] = static_cast<std::uint32_t>(fv->idx());
        }
        if (corners == 3) {
            indices.insert(indices.end(), corner.begin(), corner.end());
        } else if (bad++ == 0) {
            first_bad = f.idx();
            first_bad_corners = corners;
        }
    }
    if (bad > 0) {
        throw Error(VT_ERR_INVALID_ARGUMENT,
                    who + "invalid mesh: face " + std::to_string(first_bad) + " has " +
                        std::to_string(first_bad_corners) +
                        " corners, but vtile tiles triangle meshes only (" +
                        std::to_string(bad) +
                        (bad == 1 ? " face is not a triangle" : " faces are not triangles") +
                        "; triangulate the mesh first)");
    }
    return indices;
}

template <class Mesh>
ResultPtr run(const Mesh& mesh, const Options& options, const std::vector<std::uint32_t>& indices) {
    vt_options o = vt_options_default();
    o.target_tiles = options.target_tiles;
    o.seed = options.seed;
    o.cut_ratio = options.cut_ratio;
    o.method = static_cast<vt_method>(options.method);

    using Point = typename Mesh::Point;
    using S = scalar_t<Point>;
    constexpr std::size_t dim = OpenMesh::vector_traits<Point>::size_;
    static_assert(dim >= 3, "vtile::tile needs 3D points");
    const std::size_t n = mesh.n_vertices();
    vt_result* raw = nullptr;
    vt_status status;
    Progress progress(options.progress);
    const vt_progress_fn cb = progress.callback();
    void* const ud = progress.userdata();
    if constexpr (std::is_same_v<S, float>) {
        status = vt_tile(&o, n ? &mesh.point(OpenMesh::VertexHandle(0))[0] : nullptr, n,
                         sizeof(Point), indices.data(), indices.size(), cb, ud, &raw);
    } else if constexpr (std::is_same_v<S, double>) {
        status = vt_tile_f64(&o, n ? &mesh.point(OpenMesh::VertexHandle(0))[0] : nullptr, n,
                             sizeof(Point), indices.data(), indices.size(), cb, ud, &raw);
    } else {
        std::vector<double> xyz;
        xyz.reserve(3 * n);
        for (std::size_t i = 0; i < n; ++i) {
            const Point& p = mesh.point(OpenMesh::VertexHandle(static_cast<int>(i)));
            for (int k = 0; k < 3; ++k) xyz.push_back(static_cast<double>(p[k]));
        }
        status = vt_tile_f64(&o, xyz.data(), n, 0, indices.data(), indices.size(), cb, ud, &raw);
    }
    ResultPtr result(raw);  // owns the handle before anything else can throw
    progress.rethrow();
    check(status);
    if (!result) throw Error(VT_ERR_INTERNAL, "vtile::tile: vt_tile returned VT_OK but no result");
    return result;
}


// Writes base points as property::base_face and property::base_uv on the
// first points.size() vertices of `m`.
template <class Mesh>
void set_base_points(Mesh& m, const std::vector<vt_base_point>& points) {
    auto face = OpenMesh::VProp<int>(m, property::base_face);
    auto uv = OpenMesh::VProp<OpenMesh::Vec2d>(m, property::base_uv);
    face.set_persistent(true);  // written by OpenMesh::IO with Options::Custom
    for (std::size_t i = 0; i < points.size(); ++i) {
        const OpenMesh::VertexHandle v(static_cast<int>(i));
        const vt_base_point& p = points[i];
        if (p.face == VT_NO_INDEX) {
            face[v] = -1;
            uv[v] = OpenMesh::Vec2d(0, 0);
        } else {
            face[v] = static_cast<int>(p.face);
            uv[v] = OpenMesh::Vec2d(p.u, p.v);
        }
    }
}

// prop[element i] = handle `indices[i]`, for a property of handles.
template <class Prop>
void set_all(Prop&& prop, const std::vector<std::uint32_t>& indices) {
    using Element = typename std::decay_t<Prop>::Handle;
    using Value = typename std::decay_t<Prop>::Value;
    for (std::size_t i = 0; i < indices.size(); ++i) {
        prop[Element(static_cast<int>(i))] = Value(static_cast<int>(indices[i]));
    }
}

// Fills `out` with vertices and triangles; throws Error if OpenMesh refuses
// a triangle (it cannot represent some configurations, e.g. a complex edge).
template <class Mesh>
void build_mesh(Mesh& out, const std::vector<double>& xyz, const std::vector<std::uint32_t>& tri,
                const char* which) {
    const std::size_t nv = xyz.size() / 3, nf = tri.size() / 3;
    out.reserve(nv, 3 * nf / 2 + 3, nf);  // edges: about 3F/2; OpenMesh grows as needed
    std::vector<OpenMesh::VertexHandle> vh(nv);
    for (std::size_t i = 0; i < nv; ++i) {
        vh[i] = out.add_vertex(to_point<typename Mesh::Point>(&xyz[3 * i]));
    }
    for (std::size_t i = 0; i < nf; ++i) {
        const std::uint32_t a = tri[3 * i], b = tri[3 * i + 1], c = tri[3 * i + 2];
        if (a >= nv || b >= nv || c >= nv) {
            throw Error(VT_ERR_INTERNAL, std::string("vtile::tile: ") + which + " triangle " +
                                             std::to_string(i) + " refers to a missing vertex");
        }
        const OpenMesh::FaceHandle f = out.add_face(vh[a], vh[b], vh[c]);
        if (!f.is_valid()) {
            throw Error(VT_ERR_INTERNAL,
                        std::string("vtile::tile: OpenMesh refused triangle ") + std::to_string(i) +
                            " (" + std::to_string(a) + ", " + std::to_string(b) + ", " +
                            std::to_string(c) + ") of the " + which +
                            " (complex edge or vertex in OpenMesh's halfedge structure); " +
                            std::to_string(i) + " of " + std::to_string(nf) +
                            " triangles were added. Please report it with the mesh");
        }
    }
}


// The tile of each input vertex and face (VT_NO_TILE for none).
struct InputTiles {
    std::vector<std::uint32_t> vertex;
    std::vector<std::uint32_t> face;
};

// The input's tiles out of `r`, or Error if they are not of `mesh`.
template <class Mesh>
InputTiles fetch_input_tiles(const vt_result* r, const Mesh& mesh) {
    const std::size_t nv = vt_result_vertex_count(r);
    if (nv != mesh.n_vertices()) {
        throw Error(VT_ERR_INTERNAL, "vtile::tile: the result has " + std::to_string(nv) +
                                         " input vertices, the mesh " +
                                         std::to_string(mesh.n_vertices()));
    }
    InputTiles in;
    in.vertex = fetch<std::uint32_t>(r, vt_result_vertex_tiles, nv);
    in.face = fetch<std::uint32_t>(r, vt_result_face_tiles, vt_result_triangle_count(r));
    if (in.face.size() != mesh.n_faces()) {
        throw Error(VT_ERR_INTERNAL, "vtile::tile: the result has " +
                                         std::to_string(in.face.size()) +
                                         " input triangles, the mesh " +
                                         std::to_string(mesh.n_faces()) + " faces");
    }
    return in;
}

// The tiles' colours and statistics and the run's statistics into `out`.
template <class Mesh>
void fetch_tiles_and_stats(const vt_result* r, Result<Mesh>& out) {
    const auto rgb = fetch<std::uint8_t>(r, vt_result_tile_colors, 3 * out.tile_count);
    out.tile_colors.resize(out.tile_count);
    for (std::size_t t = 0; t < out.tile_count; ++t) {
        out.tile_colors[t] = {rgb[3 * t], rgb[3 * t + 1], rgb[3 * t + 2]};
    }
    out.tile_stats = fetch<TileStats>(r, vt_result_tile_stats, out.tile_count);
    check(vt_result_run_stats(r, &out.stats));
}

// The colour of tile `t`; Error if there is no such tile.
template <class Mesh>
typename Mesh::Color tile_color(const Result<Mesh>& out, std::uint32_t t) {
    if (t >= out.tile_count) {
        throw Error(VT_ERR_INTERNAL, "vtile::tile: tile " + std::to_string(t) + " out of range (" +
                                         std::to_string(out.tile_count) + " tiles)");
    }
    return to_color<typename Mesh::Color>(out.tile_colors[t]);
}

// Result::retriangulated, with its tiles, sources and colours.
template <class Mesh>
void fill_retriangulated(const vt_result* r, Result<Mesh>& out) {
    using OpenMesh::FaceHandle;
    const std::size_t n = vt_result_retri_triangle_count(r);
    build_mesh(out.retriangulated,
               fetch<double>(r, vt_result_retri_positions, 3 * vt_result_retri_vertex_count(r)),
               fetch<std::uint32_t>(r, vt_result_retri_indices, 3 * n), "retriangulated mesh");
    const auto tiles = fetch<std::uint32_t>(r, vt_result_retri_face_tile, n);
    const auto sources = fetch<std::uint32_t>(r, vt_result_retri_face_source, n);
    auto ftile = OpenMesh::FProp<int>(out.retriangulated, property::tile);
    auto fsource = OpenMesh::FProp<FaceHandle>(out.retriangulated, property::source);
    ftile.set_persistent(true);  // written by OpenMesh::IO with Options::Custom
    out.retriangulated.request_face_colors();
    for (std::size_t i = 0; i < n; ++i) {
        const FaceHandle f(static_cast<int>(i));
        ftile[f] = static_cast<int>(tiles[i]);
        fsource[f] = FaceHandle(static_cast<int>(sources[i]));
        out.retriangulated.set_color(f, tile_color(out, tiles[i]));
    }
}

// Result::base, with its colours, seeds and sources. Seeds and triple
// points are input vertices and faces with Method::Vertex, input faces and
// vertices with Method::Face.
template <class Mesh>
void fill_base(const vt_result* r, const Options& options, Result<Mesh>& out) {
    using OpenMesh::FaceHandle;
    using OpenMesh::VertexHandle;
    const std::size_t n = vt_result_base_triangle_count(r);
    build_mesh(out.base,
               fetch<double>(r, vt_result_base_positions, 3 * vt_result_base_vertex_count(r)),
               fetch<std::uint32_t>(r, vt_result_base_indices, 3 * n), "base mesh");
    const auto seeds = fetch<std::uint32_t>(r, vt_result_tile_seeds, out.tile_count);
    const auto sources = fetch<std::uint32_t>(r, vt_result_base_face_source, n);
    out.base.request_vertex_colors();
    for (std::size_t t = 0; t < out.tile_count; ++t) {
        out.base.set_color(VertexHandle(static_cast<int>(t)),
                           tile_color(out, static_cast<std::uint32_t>(t)));
    }
    if (options.method == Method::Face) {
        set_all(OpenMesh::VProp<FaceHandle>(out.base, property::seed_face), seeds);
        set_all(OpenMesh::FProp<VertexHandle>(out.base, property::source_vertex), sources);
    } else {
        set_all(OpenMesh::VProp<VertexHandle>(out.base, property::seed), seeds);
        set_all(OpenMesh::FProp<FaceHandle>(out.base, property::source), sources);
    }
}

// Error if a base point of `what` lies in a triangle the base mesh does not
// have.
inline void check_base_points(const std::vector<vt_base_point>& points, std::size_t base_faces,
                              const char* what) {
    for (std::size_t i = 0; i < points.size(); ++i) {
        if (points[i].face != VT_NO_INDEX && points[i].face >= base_faces) {
            throw Error(VT_ERR_INTERNAL, std::string("vtile::tile: ") + what + " vertex " +
                                             std::to_string(i) + " lies in base triangle " +
                                             std::to_string(points[i].face) + " of " +
                                             std::to_string(base_faces));
        }
    }
}

// The parametrization and the remesh (vt_remesh_new, after fill_base):
// Result::remesh and its measures. Returns the input's base points, for
// write_input (the input is written last).
template <class Mesh>
std::vector<vt_base_point> fill_remesh(const vt_result* r, const Options& options,
                                       Result<Mesh>& out) {
    vt_remesh_options ro = vt_remesh_options_default();
    ro.level = options.remesh_level;
    ro.max_bytes = options.remesh_max_bytes;
    ro.measure = options.remesh_measure ? 1u : 0u;
    vt_remesh* raw = nullptr;
    const vt_status status = vt_remesh_new(r, &ro, &raw);
    const RemeshPtr remesh(raw);
    check(status);
    if (!remesh) {
        throw Error(VT_ERR_INTERNAL, "vtile::tile: vt_remesh_new returned VT_OK but no remesh");
    }
    const vt_remesh* rm = remesh.get();
    const std::size_t rv = vt_remesh_vertex_count(rm), rt = vt_remesh_triangle_count(rm);
    build_mesh(out.remesh, fetch<double>(rm, vt_remesh_positions, 3 * rv),
               fetch<std::uint32_t>(rm, vt_remesh_indices, 3 * rt), "remesh");
    const std::size_t base_faces = out.base.n_faces();
    const auto remesh_points = fetch<vt_base_point>(rm, vt_remesh_base_points, rv);
    check_base_points(remesh_points, base_faces, "remesh");
    set_base_points(out.remesh, remesh_points);
    auto input_points =
        fetch<vt_base_point>(rm, vt_remesh_input_base_points, vt_result_vertex_count(r));
    check_base_points(input_points, base_faces, "input");
    check(vt_remesh_get_measures(rm, &out.remesh_measures));
    return input_points;
}

// prop[element i] = tile `tiles[i]` (-1 for VT_NO_TILE) and, when `colors`,
// its colour, for the input's vertices or faces.
template <class Mesh, class Prop>
void set_tiles(Mesh& mesh, Prop&& prop, const std::vector<std::uint32_t>& tiles, bool colors,
               const Result<Mesh>& out) {
    using Element = typename std::decay_t<Prop>::Handle;
    const auto no_color = to_color<typename Mesh::Color>(no_tile_color);
    prop.set_persistent(true);  // written by OpenMesh::IO with Options::Custom
    for (std::size_t i = 0; i < tiles.size(); ++i) {
        const Element e(static_cast<int>(i));
        const std::uint32_t t = tiles[i];
        prop[e] = t == VT_NO_TILE ? -1 : static_cast<int>(t);
        if (colors) mesh.set_color(e, t == VT_NO_TILE ? no_color : tile_color(out, t));
    }
}

// The input's properties and colours, after every check (so that the mesh
// stays unchanged if one throws).
template <class Mesh>
void write_input(Mesh& mesh, const Result<Mesh>& out, const InputTiles& in,
                 const std::vector<vt_base_point>* base_points) {
    for (const auto* tiles : {&in.vertex, &in.face}) {
        for (const std::uint32_t t : *tiles) {
            if (t != VT_NO_TILE) tile_color(out, t);  // throws on a tile out of range
        }
    }
    set_tiles(mesh, OpenMesh::VProp<int>(mesh, property::tile), in.vertex,
              mesh.has_vertex_colors(), out);
    set_tiles(mesh, OpenMesh::FProp<int>(mesh, property::tile), in.face, mesh.has_face_colors(),
              out);
    if (base_points != nullptr) set_base_points(mesh, *base_points);
}

}  // namespace detail

/// Tiles `mesh` (an OpenMesh triangle mesh: TriMesh_ArrayKernelT with any
/// traits; a PolyMesh is accepted only if every face is a triangle).
///
/// On success writes OpenMesh::VProp<int> and OpenMesh::FProp<int> named
/// vtile::property::tile on the mesh (the tile of each vertex and face, -1
/// for none) and, if the mesh has vertex or face colours (traits, or
/// mesh.request_vertex_colors() / request_face_colors() before the call),
/// the tile colour of every vertex or face (no_tile_color for -1); returns
/// the retriangulated and base meshes and the statistics. On failure throws
/// vtile::Error and leaves the mesh unchanged. The mesh must have no deleted
/// elements (garbage_collection()). A face with more than three corners is
/// an Error with VT_ERR_INVALID_ARGUMENT; an invalid mesh gives the C API's
/// status (VT_ERR_NON_MANIFOLD_VERTEX, ...) and message, naming the element
/// by its OpenMesh index.
///
/// With Options::remesh_level = j > 0 it also parametrizes the input over
/// the base mesh and remeshes it (vt_remesh_new): Result::remesh, and
/// property::base_face and property::base_uv on the input's vertices (the
/// parametrization) and on the remesh's. A level whose remesh would not fit
/// in Options::remesh_max_bytes (or 32-bit indices) throws vtile::Error with
/// VT_ERR_TOO_LARGE before anything is allocated; with Method::Face, which
/// has no parametrization, VT_ERR_UNSUPPORTED. The mesh is unchanged then.
template <class Mesh>
Result<Mesh> tile(Mesh& mesh, const Options& options = Options{}) {
    const std::vector<std::uint32_t> indices = detail::input_triangles(mesh);
    const ResultPtr handle = detail::run(mesh, options, indices);
    const vt_result* r = handle.get();

    Result<Mesh> out;
    out.tile_count = vt_result_tile_count(r);
    const detail::InputTiles in = detail::fetch_input_tiles(r, mesh);
    detail::fetch_tiles_and_stats(r, out);
    detail::fill_retriangulated(r, out);
    detail::fill_base(r, options, out);
    std::vector<vt_base_point> input_base_points;
    if (options.remesh_level > 0) input_base_points = detail::fill_remesh(r, options, out);
    // The input, last, so that it stays unchanged if anything above throws.
    detail::write_input(mesh, out, in, options.remesh_level > 0 ? &input_base_points : nullptr);
    return out;
}

}  // namespace vtile

#endif  // VTILE_OPENMESH_HPP
