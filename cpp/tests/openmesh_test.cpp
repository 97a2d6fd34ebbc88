// Tests of the OpenMesh adapter (cpp/include/vtile/openmesh.hpp).
//
// The checks use OpenMesh's own topology, independently of vtile's verifier:
// halfedge boundary loops, OpenMesh's element counts for the Euler
// characteristic, OpenMesh's manifold tests. Meshes are generated here (torus,
// open grid, cylinder, a genus-2 polycube surface) or read with OpenMesh::IO
// from ../shared/meshes (VTILE_SHARED_MESHES_DIR; skipped when absent), and
// the same files are tiled by the vtile command line (VTILE_CLI_PATH) to
// compare tile ids.
#include <vtile/openmesh.hpp>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <unistd.h>
#include <utility>
#include <vector>

#ifndef VTILE_CLI_PATH
#error "VTILE_CLI_PATH (the vtile command line) must be defined by the build"
#endif
#ifndef VTILE_SHARED_MESHES_DIR
#error "VTILE_SHARED_MESHES_DIR (../shared/meshes) must be defined by the build"
#endif

namespace fs = std::filesystem;

namespace {

using Mesh = OpenMesh::TriMesh_ArrayKernelT<>;
using Poly = OpenMesh::PolyMesh_ArrayKernelT<>;

// Double positions and float RGBA colours built into the traits.
struct DoubleTraits : OpenMesh::DefaultTraits {
    using Point = OpenMesh::Vec3d;
    using Normal = OpenMesh::Vec3d;
    using Color = OpenMesh::Vec4f;
    VertexAttributes(OpenMesh::Attributes::Color);
};
using MeshD = OpenMesh::TriMesh_ArrayKernelT<DoubleTraits>;

const double PI = 3.14159265358979323846;

// ---------------------------------------------------------------------------
// Generated meshes (test fixtures).

template <class M>
typename M::Point point(double x, double y, double z) {
    using S = typename OpenMesh::vector_traits<typename M::Point>::value_type;
    return typename M::Point(static_cast<S>(x), static_cast<S>(y), static_cast<S>(z));
}

template <class M>
void add_tri(M& m, int a, int b, int c) {
    const auto f = m.add_face(OpenMesh::VertexHandle(a), OpenMesh::VertexHandle(b),
                              OpenMesh::VertexHandle(c));
    ASSERT_TRUE(f.is_valid()) << "generator: OpenMesh refused triangle " << a << " " << b << " "
                              << c;
}

// Torus, nu x nv quads split into triangles; closed, genus 1.
template <class M = Mesh>
M torus(int nu, int nv, double R = 3.0, double r = 1.0) {
    M m;
    for (int i = 0; i < nu; ++i) {
        for (int j = 0; j < nv; ++j) {
            const double u = 2 * PI * i / nu, v = 2 * PI * j / nv;
            m.add_vertex(point<M>((R + r * std::cos(v)) * std::cos(u),
                                  (R + r * std::cos(v)) * std::sin(u), r * std::sin(v)));
        }
    }
    auto id = [&](int i, int j) { return ((i + nu) % nu) * nv + (j + nv) % nv; };
    for (int i = 0; i < nu; ++i) {
        for (int j = 0; j < nv; ++j) {
            add_tri(m, id(i, j), id(i + 1, j), id(i + 1, j + 1));
            add_tri(m, id(i, j), id(i + 1, j + 1), id(i, j + 1));
        }
    }
    return m;
}

// Open grid, nx x ny quads on a gentle bump: a disk, one boundary loop.
template <class M = Mesh>
M grid(int nx, int ny) {
    M m;
    for (int j = 0; j <= ny; ++j) {
        for (int i = 0; i <= nx; ++i) {
            const double x = double(i) / nx, y = double(j) / ny;
            m.add_vertex(point<M>(x, y, 0.15 * std::sin(3 * x) * std::cos(2 * y)));
        }
    }
    auto id = [&](int i, int j) { return j * (nx + 1) + i; };
    for (int j = 0; j < ny; ++j) {
        for (int i = 0; i < nx; ++i) {
            add_tri(m, id(i, j), id(i + 1, j), id(i + 1, j + 1));
            add_tri(m, id(i, j), id(i + 1, j + 1), id(i, j + 1));
        }
    }
    return m;
}

// Open cylinder, n around, h high: two boundary loops.
template <class M = Mesh>
M cylinder(int n, int h) {
    M m;
    for (int j = 0; j <= h; ++j) {
        for (int i = 0; i < n; ++i) {
            const double a = 2 * PI * i / n;
            m.add_vertex(point<M>(std::cos(a), std::sin(a), 4.0 * j / h));
        }
    }
    auto id = [&](int i, int j) { return j * n + (i + n) % n; };
    for (int j = 0; j < h; ++j) {
        for (int i = 0; i < n; ++i) {
            add_tri(m, id(i, j), id(i + 1, j), id(i + 1, j + 1));
            add_tri(m, id(i, j), id(i + 1, j + 1), id(i, j + 1));
        }
    }
    return m;
}

// The surface of a 3 x 5 x 1 slab of unit cubes with two cubes taken out
// (at (1, 1) and (1, 3)): a closed surface of genus 2. Each exposed cube face
// is a k x k grid; lattice points are shared, so the surface is welded.
template <class M = Mesh>
M genus2(int k) {
    auto filled = [](int x, int y, int z) {
        if (x < 0 || x >= 3 || y < 0 || y >= 5 || z != 0) return false;
        return !(x == 1 && (y == 1 || y == 3));
    };
    M m;
    std::map<std::array<int, 3>, int> ids;
    auto vertex = [&](std::array<int, 3> p) {
        auto it = ids.find(p);
        if (it != ids.end()) return it->second;
        const int id = static_cast<int>(m.n_vertices());
        m.add_vertex(point<M>(double(p[0]) / k, double(p[1]) / k, double(p[2]) / k));
        ids.emplace(p, id);
        return id;
    };
    for (int x = 0; x < 3; ++x) {
        for (int y = 0; y < 5; ++y) {
            if (!filled(x, y, 0)) continue;
            for (int axis = 0; axis < 3; ++axis) {
                for (int side = 0; side < 2; ++side) {
                    std::array<int, 3> c = {x, y, 0}, nb = c;
                    nb[axis] += side ? 1 : -1;
                    if (filled(nb[0], nb[1], nb[2])) continue;
                    // The face lies in the plane axis = c[axis] + side; u, v
                    // span it, in an order that makes the normal point out.
                    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
                    for (int a = 0; a < k; ++a) {
                        for (int b = 0; b < k; ++b) {
                            auto corner = [&](int da, int db) {
                                std::array<int, 3> p;
                                p[axis] = (c[axis] + side) * k;
                                p[u] = c[u] * k + a + da;
                                p[v] = c[v] * k + b + db;
                                return vertex(p);
                            };
                            const int p00 = corner(0, 0), p10 = corner(1, 0), p11 = corner(1, 1),
                                      p01 = corner(0, 1);
                            if (side) {
                                add_tri(m, p00, p10, p11);
                                add_tri(m, p00, p11, p01);
                            } else {
                                add_tri(m, p00, p11, p10);
                                add_tri(m, p00, p01, p11);
                            }
                        }
                    }
                }
            }
        }
    }
    return m;
}

// ---------------------------------------------------------------------------
// Topology with OpenMesh.

struct Topology {
    long vertices = 0;  // vertices in at least one face
    long edges = 0;
    long faces = 0;
    int boundary_loops = 0;
    int components = 0;
    std::vector<int> non_manifold_vertices;  // by OpenMesh's is_manifold
    std::vector<int> dangling_edges;         // edges in no face
    long euler() const { return vertices - edges + faces; }
};

// Counts with OpenMesh.
template <class M>
Topology topology(const M& m) {
    Topology t;
    for (auto v : m.vertices()) {
        if (m.is_isolated(v)) continue;
        ++t.vertices;
        if (!m.is_manifold(v)) t.non_manifold_vertices.push_back(v.idx());
    }
    for (auto e : m.edges()) {
        ++t.edges;
        if (m.is_boundary(m.halfedge_handle(e, 0)) && m.is_boundary(m.halfedge_handle(e, 1))) {
            t.dangling_edges.push_back(e.idx());
        }
    }
    t.faces = static_cast<long>(m.n_faces());
    // Boundary loops, walked along OpenMesh's boundary halfedges.
    std::vector<char> seen(m.n_halfedges(), 0);
    for (auto h : m.halfedges()) {
        if (!m.is_boundary(h) || seen[h.idx()]) continue;
        ++t.boundary_loops;
        auto g = OpenMesh::HalfedgeHandle(h);
        std::size_t steps = 0;
        do {
            seen[g.idx()] = 1;
            g = m.next_halfedge_handle(g);
            if (++steps > m.n_halfedges()) {
                ADD_FAILURE() << "boundary loop from halfedge " << h.idx() << " does not close";
                return t;
            }
        } while (g != h);
    }
    // Components, through faces sharing an edge.
    std::vector<char> done(m.n_faces(), 0);
    for (auto f0 : m.faces()) {
        if (done[f0.idx()]) continue;
        ++t.components;
        std::vector<OpenMesh::FaceHandle> stack = {f0};
        done[f0.idx()] = 1;
        while (!stack.empty()) {
            const auto f = stack.back();
            stack.pop_back();
            for (auto ff = m.cff_iter(f); ff.is_valid(); ++ff) {
                if (!done[ff->idx()]) {
                    done[ff->idx()] = 1;
                    stack.push_back(*ff);
                }
            }
        }
    }
    return t;
}

int property_tile(const Mesh& m, OpenMesh::VertexHandle v) {
    return OpenMesh::getProperty<OpenMesh::VertexHandle, int>(const_cast<Mesh&>(m),
                                                              vtile::property::tile)[v];
}

// A manifold for OpenMesh: every vertex manifold, no edge without a face.
template <class M>
Topology manifold_topology(const M& m, const char* what) {
    Topology t = topology(m);
    EXPECT_TRUE(t.non_manifold_vertices.empty())
        << what << ": " << t.non_manifold_vertices.size()
        << " vertices OpenMesh calls non-manifold, the first " << t.non_manifold_vertices[0];
    EXPECT_TRUE(t.dangling_edges.empty())
        << what << ": " << t.dangling_edges.size() << " edges in no face, the first "
        << t.dangling_edges[0];
    return t;
}

// Every tile is a disk of the retriangulated mesh: its faces are connected
// through edges, V - E + F = 1 and it has one boundary loop, walked along
// the halfedges whose opposite lies outside the tile.
template <class M>
void expect_tiles_are_disks(const M& retri, std::size_t tile_count) {
    OpenMesh::FPropHandleT<int> ph;
    ASSERT_TRUE(retri.get_property_handle(ph, vtile::property::tile));
    std::vector<std::vector<OpenMesh::FaceHandle>> faces(tile_count);
    for (auto f : retri.faces()) {
        const int t = retri.property(ph, f);
        ASSERT_GE(t, 0);
        ASSERT_LT(static_cast<std::size_t>(t), tile_count);
        faces[t].push_back(f);
    }
    auto tile_of = [&](OpenMesh::HalfedgeHandle h) {
        const auto f = retri.face_handle(h);
        return f.is_valid() ? retri.property(ph, f) : -1;
    };
    int bad = 0;
    for (std::size_t t = 0; t < tile_count && bad < 5; ++t) {
        const int ti = static_cast<int>(t);
        std::vector<int> vs, es;
        std::vector<OpenMesh::HalfedgeHandle> border;
        for (auto f : faces[t]) {
            for (auto h = retri.cfh_iter(f); h.is_valid(); ++h) {
                vs.push_back(retri.to_vertex_handle(*h).idx());
                es.push_back(retri.edge_handle(*h).idx());
                if (tile_of(retri.opposite_halfedge_handle(*h)) != ti) border.push_back(*h);
            }
        }
        std::sort(vs.begin(), vs.end());
        vs.erase(std::unique(vs.begin(), vs.end()), vs.end());
        std::sort(es.begin(), es.end());
        es.erase(std::unique(es.begin(), es.end()), es.end());
        const long euler = long(vs.size()) - long(es.size()) + long(faces[t].size());
        // Boundary loops of the tile.
        std::set<int> open;
        for (auto h : border) open.insert(h.idx());
        int loops = 0;
        while (!open.empty()) {
            ++loops;
            const OpenMesh::HalfedgeHandle start(*open.begin());
            auto h = start;
            std::size_t steps = 0;
            do {
                open.erase(h.idx());
                // Next border halfedge: turn around to_vertex(h) inside the tile.
                auto g = retri.next_halfedge_handle(h);
                while (tile_of(retri.opposite_halfedge_handle(g)) == ti) {
                    g = retri.next_halfedge_handle(retri.opposite_halfedge_handle(g));
                }
                h = g;
            } while (h != start && ++steps <= border.size());
            if (h != start) {
                ADD_FAILURE() << "tile " << t << ": border walk does not close";
                break;
            }
        }
        // Connected through edges.
        std::set<int> in_tile;
        for (auto f : faces[t]) in_tile.insert(f.idx());
        std::set<int> reached;
        std::vector<OpenMesh::FaceHandle> stack;
        if (!faces[t].empty()) {
            stack.push_back(faces[t][0]);
            reached.insert(faces[t][0].idx());
        }
        while (!stack.empty()) {
            const auto f = stack.back();
            stack.pop_back();
            for (auto ff = retri.cff_iter(f); ff.is_valid(); ++ff) {
                if (in_tile.count(ff->idx()) && reached.insert(ff->idx()).second) {
                    stack.push_back(*ff);
                }
            }
        }
        const bool ok = !faces[t].empty() && euler == 1 && loops == 1 && reached == in_tile;
        if (!ok) ++bad;
        EXPECT_TRUE(ok) << "tile " << t << " is not a disk: " << faces[t].size() << " faces, "
                        << "V - E + F = " << euler << ", " << loops << " boundary loops, "
                        << reached.size() << " of " << in_tile.size() << " faces connected";
    }
}

std::string color_str(const std::array<std::uint8_t, 3>& c) {
    return std::to_string(c[0]) + "," + std::to_string(c[1]) + "," + std::to_string(c[2]);
}

// Captures what OpenMesh prints on omerr (for instance "PolyMeshT::add_face:
// complex edge") while alive. One stream is connected once and for all:
// OpenMesh's mostream::disconnect leaks the wrapper connect allocated.
class OmerrCapture {
public:
    OmerrCapture() : start_(log().str().size()) {}
    std::string text() {
        omerr().flush();
        return log().str().substr(start_);
    }

private:
    static std::ostringstream& log() {
        static std::ostringstream* const stream = [] {
            auto* s = new std::ostringstream;  // reachable until exit, as OpenMesh's target
            omerr().connect(*s);
            return s;
        }();
        return *stream;
    }
    std::size_t start_;
};

// Checks everything the adapter promises about `r`, the result of tiling
// `mesh` (whose topology before the call was `in`), with OpenMesh's topology.
template <class M>
void check_result(M& mesh, const Topology& in, const vtile::Result<M>& r,
                  const vtile::Options& options) {
    const std::size_t T = r.tile_count;
    EXPECT_GT(T, 0u);
    EXPECT_EQ(r.stats.tiles, T);
    EXPECT_EQ(r.stats.verified, 1u) << "vtile's verifier rejected the result";
    EXPECT_EQ(r.tile_colors.size(), T);
    EXPECT_EQ(r.tile_stats.size(), T);
    if (options.target_tiles > 0) {
        EXPECT_GE(T, options.target_tiles);
    }

    // The input's tile property: -1 exactly on vertices in no face (on all
    // vertices with the face-based method, whose tiles are sets of faces).
    const bool by_faces = options.method == vtile::Method::Face;
    auto vt = OpenMesh::getProperty<OpenMesh::VertexHandle, int>(mesh, vtile::property::tile);
    std::vector<std::uint32_t> per_tile(T, 0);
    std::size_t unreferenced = 0;
    for (auto v : mesh.vertices()) {
        const int t = vt[v];
        if (mesh.is_isolated(v)) ++unreferenced;
        if (mesh.is_isolated(v) || by_faces) {
            EXPECT_EQ(t, -1) << "vertex " << v.idx();
            continue;
        }
        EXPECT_GE(t, 0) << "vertex " << v.idx();
        EXPECT_LT(t, static_cast<int>(T)) << "vertex " << v.idx();
        if (t >= 0 && static_cast<std::size_t>(t) < T) ++per_tile[t];
    }
    EXPECT_EQ(r.stats.unreferenced_vertices, unreferenced);
    for (std::size_t t = 0; t < T && !by_faces; ++t) {
        EXPECT_EQ(r.tile_stats[t].vertices, per_tile[t]) << "tile " << t;
    }
    // The input's face property: with the vertex-based method the tile of all
    // three corners, or -1; with the face-based one the tile of the face in
    // the retriangulated mesh (which is the input's triangles).
    auto ft_in = OpenMesh::getProperty<OpenMesh::FaceHandle, int>(mesh, vtile::property::tile);
    std::optional<OpenMesh::FProp<int>> retri_ft;
    if (by_faces) {
        retri_ft.emplace(OpenMesh::getProperty<OpenMesh::FaceHandle, int>(
            const_cast<M&>(r.retriangulated), vtile::property::tile));
    }
    for (auto f : mesh.faces()) {
        int want = -2;
        if (by_faces) {
            want = (*retri_ft)[f];
        } else {
            std::set<int> corners;
            for (auto v : mesh.fv_range(f)) corners.insert(vt[v]);
            want = corners.size() == 1 ? *corners.begin() : -1;
        }
        EXPECT_EQ(ft_in[f], want) << "input face " << f.idx();
        if (mesh.has_face_colors()) {
            EXPECT_EQ(mesh.color(f), vtile::to_color<typename M::Color>(
                                         want < 0 ? vtile::no_tile_color : r.tile_colors[want]))
                << "colour of input face " << f.idx();
        }
    }
    if (mesh.has_vertex_colors()) {
        for (auto v : mesh.vertices()) {
            const int t = vt[v];
            const auto want = t < 0 ? vtile::no_tile_color : r.tile_colors[t];
            EXPECT_EQ(mesh.color(v), vtile::to_color<typename M::Color>(want))
                << "colour of vertex " << v.idx();
        }
    }

    // The base mesh: one vertex per tile at its seed, a manifold with the
    // input's Euler characteristic, boundary loops and components.
    const M& base = r.base;
    EXPECT_EQ(base.n_vertices(), T);
    const Topology b = manifold_topology(base, "base mesh");
    EXPECT_EQ(b.vertices, static_cast<long>(T)) << "base mesh has isolated vertices";
    EXPECT_EQ(b.euler(), in.euler()) << "Euler characteristic of the base mesh (V " << b.vertices
                                     << ", E " << b.edges << ", F " << b.faces << ")";
    EXPECT_EQ(b.boundary_loops, in.boundary_loops);
    EXPECT_EQ(b.components, in.components);
    ASSERT_TRUE(base.has_vertex_colors());
    for (auto v : base.vertices()) {
        EXPECT_EQ(base.color(v), vtile::to_color<typename M::Color>(r.tile_colors[v.idx()]));
    }
    if (!by_faces) {
        // Seeds are input vertices of their own tile; base vertices sit on them.
        auto seed = OpenMesh::getProperty<OpenMesh::VertexHandle, OpenMesh::VertexHandle>(
            const_cast<M&>(base), vtile::property::seed);
        for (auto v : base.vertices()) {
            const OpenMesh::VertexHandle s = seed[v];
            ASSERT_TRUE(s.is_valid() && s.idx() < static_cast<int>(mesh.n_vertices()))
                << "seed of base vertex " << v.idx();
            EXPECT_EQ(vt[s], v.idx()) << "the seed of tile " << v.idx() << " is in another tile";
            EXPECT_EQ(base.point(v), mesh.point(s))
                << "base vertex " << v.idx() << " is not at its seed";
        }
        OpenMesh::FPropHandleT<OpenMesh::FaceHandle> bsrc;
        ASSERT_TRUE(base.get_property_handle(bsrc, vtile::property::source));
        for (auto f : base.faces()) {
            const auto s = base.property(bsrc, f);
            EXPECT_TRUE(s.is_valid() && s.idx() < static_cast<int>(mesh.n_faces()));
        }
    } else {
        // Seeds are input faces of their own tile (the retriangulated mesh is
        // the input's triangles); triple points are input vertices.
        ASSERT_EQ(r.retriangulated.n_faces(), mesh.n_faces());
        auto seed = OpenMesh::getProperty<OpenMesh::VertexHandle, OpenMesh::FaceHandle>(
            const_cast<M&>(base), vtile::property::seed_face);
        auto ftile = OpenMesh::getProperty<OpenMesh::FaceHandle, int>(
            const_cast<M&>(r.retriangulated), vtile::property::tile);
        for (auto v : base.vertices()) {
            const OpenMesh::FaceHandle s = seed[v];
            ASSERT_TRUE(s.is_valid() && s.idx() < static_cast<int>(mesh.n_faces()))
                << "seed of base vertex " << v.idx();
            EXPECT_EQ(ftile[s], v.idx()) << "the seed of tile " << v.idx() << " is in another tile";
        }
        OpenMesh::FPropHandleT<OpenMesh::VertexHandle> bsrc;
        ASSERT_TRUE(base.get_property_handle(bsrc, vtile::property::source_vertex));
        for (auto f : base.faces()) {
            const auto s = base.property(bsrc, f);
            EXPECT_TRUE(s.is_valid() && s.idx() < static_cast<int>(mesh.n_vertices()));
        }
    }

    // The retriangulated mesh: the input's vertices first and unmoved, the
    // input's topology, and every tile a disk.
    const M& retri = r.retriangulated;
    ASSERT_GE(retri.n_vertices(), mesh.n_vertices());
    std::size_t moved = 0;
    for (auto v : mesh.vertices()) {
        if (!(retri.point(v) == mesh.point(v)) && moved++ == 0) {
            ADD_FAILURE() << "retriangulated vertex " << v.idx() << " moved";
        }
    }
    EXPECT_EQ(moved, 0u);
    const Topology rt = manifold_topology(retri, "retriangulated mesh");
    EXPECT_EQ(rt.euler(), in.euler());
    EXPECT_EQ(rt.boundary_loops, in.boundary_loops);
    EXPECT_EQ(rt.components, in.components);
    expect_tiles_are_disks(retri, T);
    OpenMesh::FPropHandleT<int> ftile;
    ASSERT_TRUE(retri.get_property_handle(ftile, vtile::property::tile));
    std::vector<std::uint32_t> triangles(T, 0);
    for (auto f : retri.faces()) ++triangles[retri.property(ftile, f)];
    for (std::size_t t = 0; t < T; ++t) {
        EXPECT_EQ(r.tile_stats[t].triangles, triangles[t]) << "tile " << t;
    }

    // Tile adjacency: base edges are exactly the pairs of tiles that share a
    // retriangulated edge; such tiles have different colours.
    OpenMesh::FPropHandleT<int> ft;
    ASSERT_TRUE(retri.get_property_handle(ft, vtile::property::tile));
    ASSERT_TRUE(retri.has_face_colors());
    std::set<std::pair<int, int>> adjacent, base_edges;
    for (auto e : retri.edges()) {
        const auto f0 = retri.face_handle(retri.halfedge_handle(e, 0));
        const auto f1 = retri.face_handle(retri.halfedge_handle(e, 1));
        if (!f0.is_valid() || !f1.is_valid()) continue;
        const int a = retri.property(ft, f0), c = retri.property(ft, f1);
        if (a != c) adjacent.insert({std::min(a, c), std::max(a, c)});
    }
    for (auto f : retri.faces()) {
        EXPECT_EQ(retri.color(f),
                  vtile::to_color<typename M::Color>(r.tile_colors[retri.property(ft, f)]));
    }
    for (auto e : base.edges()) {
        const int a = base.from_vertex_handle(base.halfedge_handle(e, 0)).idx();
        const int c = base.to_vertex_handle(base.halfedge_handle(e, 0)).idx();
        base_edges.insert({std::min(a, c), std::max(a, c)});
    }
    EXPECT_EQ(adjacent, base_edges) << "tile adjacency differs from the base mesh's edges";
    for (const auto& [a, c] : adjacent) {
        EXPECT_NE(r.tile_colors[a], r.tile_colors[c])
            << "adjacent tiles " << a << " and " << c << " share colour " << color_str(r.tile_colors[a]);
    }
}

// Tiles `mesh` and checks the result; OpenMesh must accept every face the
// adapter adds without a word on omerr.
template <class M>
vtile::Result<M> tile_and_check(M& mesh, const vtile::Options& options = {}) {
    const Topology in = topology(mesh);  // vtile validates the input itself
    OmerrCapture omerr_text;
    vtile::Result<M> r = vtile::tile(mesh, options);
    EXPECT_EQ(omerr_text.text(), "") << "OpenMesh complained while the adapter built its meshes";
    check_result(mesh, in, r, options);
    return r;
}

// Expects `f` to throw vtile::Error with `status` and a message containing `text`.
template <class F>
void expect_error(F&& f, vt_status status, const std::string& text) {
    try {
        f();
        ADD_FAILURE() << "no vtile::Error thrown (expected " << vt_status_str(status) << ")";
    } catch (const vtile::Error& e) {
        EXPECT_EQ(e.status(), status) << vt_status_str(e.status()) << ": " << e.what();
        EXPECT_NE(std::string(e.what()).find(text), std::string::npos)
            << "message \"" << e.what() << "\" does not contain \"" << text << "\"";
    }
}

// Whether vtile::tile wrote its properties on `m`.
template <class M>
bool has_tile_property(const M& m) {
    return OpenMesh::hasProperty<OpenMesh::VertexHandle, int>(m, vtile::property::tile) ||
           OpenMesh::hasProperty<OpenMesh::FaceHandle, int>(m, vtile::property::tile);
}

// ---------------------------------------------------------------------------
// The checks themselves catch tiles that are not disks.

TEST(Checks, TilesThatAreNotDisksAreCaught) {
    Mesh annulus = cylinder(16, 4);
    OpenMesh::FProp<int>(0, annulus, vtile::property::tile);
    EXPECT_NONFATAL_FAILURE(expect_tiles_are_disks(annulus, 1), "V - E + F = 0, 2 boundary loops");

    Mesh closed = torus(12, 6);
    OpenMesh::FProp<int>(0, closed, vtile::property::tile);
    EXPECT_NONFATAL_FAILURE(expect_tiles_are_disks(closed, 1), "V - E + F = 0, 0 boundary loops");

    // A strip of 6 squares: tile 1 is the two end squares, in two pieces.
    Mesh strip = grid(6, 1);
    auto tile = OpenMesh::FProp<int>(0, strip, vtile::property::tile);
    for (int f : {0, 1, 10, 11}) tile[OpenMesh::FaceHandle(f)] = 1;
    EXPECT_NONFATAL_FAILURE(expect_tiles_are_disks(strip, 2), "tile 1 is not a disk: 4 faces");

    // Two triangles of one tile sharing only a vertex: V - E + F = 1, but
    // two boundary loops and two pieces.
    Mesh bow = grid(2, 1);  // faces 0 (0, 1, 4) and 2 (1, 2, 5) share vertex 1
    auto bt = OpenMesh::FProp<int>(0, bow, vtile::property::tile);
    bt[OpenMesh::FaceHandle(1)] = 1;
    bt[OpenMesh::FaceHandle(3)] = 2;
    EXPECT_NONFATAL_FAILURE(expect_tiles_are_disks(bow, 3),
                            "tile 0 is not a disk: 2 faces, V - E + F = 1, 2 boundary loops, 1 of 2");
}

// ---------------------------------------------------------------------------
// The API.

TEST(Adapter, OptionsDefaultsAreTheCOptions) {
    const vtile::Options o;
    const vt_options c = vt_options_default();
    EXPECT_EQ(o.target_tiles, c.target_tiles);
    EXPECT_EQ(o.seed, c.seed);
    EXPECT_EQ(o.cut_ratio, c.cut_ratio);
    EXPECT_EQ(static_cast<int>(o.method), static_cast<int>(c.method));
    EXPECT_EQ(static_cast<int>(vtile::Method::Face), static_cast<int>(VT_METHOD_FACE));
}

TEST(Adapter, ErrorIsARuntimeErrorWithTheStatus) {
    const vtile::Error e(VT_ERR_EMPTY_MESH, "vt_tile: empty");
    const std::runtime_error& base = e;
    EXPECT_STREQ(base.what(), "vt_tile: empty");
    EXPECT_EQ(e.status(), VT_ERR_EMPTY_MESH);
}

TEST(Adapter, LibraryMatchesHeader) {
    const std::string want = std::to_string(VT_VERSION_MAJOR) + "." +
                             std::to_string(VT_VERSION_MINOR) + "." +
                             std::to_string(VT_VERSION_PATCH);
    EXPECT_EQ(want, vt_version());
}

TEST(Adapter, ProgressIsReported) {
    Mesh m = torus(40, 16);
    std::vector<float> seen;
    vtile::Options o;
    o.progress = [&](float f, const char* stage) {
        EXPECT_NE(stage, nullptr);
        seen.push_back(f);
    };
    vtile::tile(m, o);
    ASSERT_FALSE(seen.empty());
    for (std::size_t i = 0; i < seen.size(); ++i) {
        EXPECT_GE(seen[i], 0.0f);
        EXPECT_LE(seen[i], 1.0f);
        if (i > 0) {
            EXPECT_GE(seen[i], seen[i - 1]);
        }
    }
    EXPECT_EQ(seen.back(), 1.0f);
}

TEST(Adapter, ProgressExceptionIsRethrownAfterTheCall) {
    Mesh m = torus(40, 16);
    vtile::Options o;
    o.progress = [](float, const char*) { throw std::logic_error("stop"); };
    EXPECT_THROW(vtile::tile(m, o), std::logic_error);
    const bool has = OpenMesh::hasProperty<OpenMesh::VertexHandle, int>(m, vtile::property::tile);
    EXPECT_FALSE(has) << "the input was changed although tiling failed";
}

// ---------------------------------------------------------------------------
// Generated meshes.

TEST(Generated, Torus) {
    Mesh m = torus(40, 16);
    m.request_vertex_colors();
    tile_and_check(m);
}

TEST(Generated, TorusWithManyTiles) {
    Mesh m = torus(48, 20);
    vtile::Options o;
    o.target_tiles = 40;
    o.seed = 7;
    const auto r = tile_and_check(m, o);
    EXPECT_GE(r.stats.seeds_target, 1u);
}

TEST(Generated, OpenGridIsADisk) {
    Mesh m = grid(24, 18);
    m.request_vertex_colors();
    const auto r = tile_and_check(m);
    EXPECT_EQ(r.stats.boundary_loops, 1u);
}

TEST(Generated, CylinderHasTwoBoundaryLoops) {
    Mesh m = cylinder(32, 20);
    const auto r = tile_and_check(m);
    EXPECT_EQ(r.stats.boundary_loops, 2u);
}

TEST(Generated, GenusTwoSurface) {
    Mesh m = genus2(4);
    const Topology t = manifold_topology(m, "generator");
    ASSERT_EQ(t.euler(), -2) << "the generator should make genus 2";
    ASSERT_EQ(t.boundary_loops, 0);
    m.request_vertex_colors();
    tile_and_check(m);
}

TEST(Generated, TwoComponents) {
    Mesh m = torus(30, 12);
    const Mesh g = grid(10, 10);
    const int offset = static_cast<int>(m.n_vertices());
    for (auto v : g.vertices()) m.add_vertex(g.point(v) + Mesh::Point(10, 0, 0));
    for (auto f : g.faces()) {
        std::vector<OpenMesh::VertexHandle> vs;
        for (auto v : g.fv_range(f)) vs.push_back(OpenMesh::VertexHandle(v.idx() + offset));
        ASSERT_TRUE(m.add_face(vs).is_valid());
    }
    const auto r = tile_and_check(m);
    EXPECT_EQ(r.stats.components, 2u);
}

TEST(Generated, UnreferencedVertexGetsNoTile) {
    Mesh m = torus(30, 12);
    const auto lonely = m.add_vertex(Mesh::Point(0, 0, 9));
    m.request_vertex_colors();
    const auto r = tile_and_check(m);
    EXPECT_EQ(property_tile(m, lonely), -1);
    EXPECT_EQ(r.stats.unreferenced_vertices, 1u);
    EXPECT_EQ(m.color(lonely), Mesh::Color(128, 128, 128));
    EXPECT_EQ(r.retriangulated.point(lonely), m.point(lonely));
}

TEST(Generated, NoColoursUnlessAsked) {
    Mesh m = torus(30, 12);
    tile_and_check(m);
    EXPECT_FALSE(m.has_vertex_colors());
    EXPECT_TRUE(has_tile_property(m));
}

TEST(Generated, DoublePointsAndFloatColoursInTraits) {
    MeshD m = torus<MeshD>(36, 14);
    ASSERT_TRUE(m.has_vertex_colors());
    const auto r = tile_and_check(m);
    for (auto v : m.vertices()) {
        const auto c = m.color(v);
        EXPECT_EQ(c[3], 1.0f);
        for (int k = 0; k < 3; ++k) EXPECT_TRUE(c[k] >= 0.0f && c[k] <= 1.0f);
    }
    // The double positions reach the C API unrounded.
    for (auto v : r.base.vertices()) {
        const auto s = OpenMesh::getProperty<OpenMesh::VertexHandle, OpenMesh::VertexHandle>(
            const_cast<MeshD&>(r.base), vtile::property::seed)[v];
        EXPECT_EQ(r.base.point(v), m.point(s));
    }
}

TEST(Generated, PolyMeshOfTriangles) {
    Poly m = torus<Poly>(30, 12);
    const auto r = tile_and_check(m);
    for (auto f : r.retriangulated.faces()) EXPECT_EQ(r.retriangulated.valence(f), 3u);
}

TEST(Generated, SameSeedSameTiles) {
    Mesh a = genus2(3), b = genus2(3);
    vtile::Options o;
    o.seed = 12345;
    o.target_tiles = 12;
    const auto ra = vtile::tile(a, o);
    const auto rb = vtile::tile(b, o);
    ASSERT_EQ(ra.tile_count, rb.tile_count);
    for (auto v : a.vertices()) ASSERT_EQ(property_tile(a, v), property_tile(b, v));
    EXPECT_EQ(ra.retriangulated.n_faces(), rb.retriangulated.n_faces());
}

TEST(Generated, TilingAgainOverwritesTheProperty) {
    Mesh m = torus(40, 16);
    vtile::Options o;
    o.target_tiles = 30;
    vtile::tile(m, o);
    o.target_tiles = 0;
    const auto r = vtile::tile(m, o);
    int max_tile = -1;
    for (auto v : m.vertices()) max_tile = std::max(max_tile, property_tile(m, v));
    EXPECT_EQ(max_tile + 1, static_cast<int>(r.tile_count));
}

// ---------------------------------------------------------------------------
// Errors: thrown as vtile::Error with the C status and a message naming the
// element, and the input left without the tile property.

TEST(Errors, QuadIsRefused) {
    Poly m;
    for (int i = 0; i < 6; ++i) m.add_vertex(Poly::Point(float(i % 3), float(i / 3), 0));
    using VH = OpenMesh::VertexHandle;
    ASSERT_TRUE(m.add_face(VH(0), VH(1), VH(4)).is_valid());
    ASSERT_TRUE(m.add_face(std::vector<VH>{VH(1), VH(2), VH(5), VH(4)}).is_valid());
    expect_error([&] { vtile::tile(m); }, VT_ERR_INVALID_ARGUMENT,
                 "face 1 has 4 corners, but vtile tiles triangle meshes only (1 face is not a "
                 "triangle;");
    EXPECT_FALSE(has_tile_property(m));
}

TEST(Errors, NaNCoordinateNamesTheVertex) {
    Mesh m = torus(20, 10);
    m.point(OpenMesh::VertexHandle(5))[1] = std::numeric_limits<float>::quiet_NaN();
    expect_error([&] { vtile::tile(m); }, VT_ERR_NON_FINITE_COORDINATE,
                 "vertex 5 has a coordinate that is NaN, infinite or beyond 1e150 in magnitude (1 such vertex)");
    EXPECT_FALSE(has_tile_property(m));
}

TEST(Errors, InfiniteCoordinateInDoubleMesh) {
    MeshD m = torus<MeshD>(20, 10);
    m.point(OpenMesh::VertexHandle(7))[2] = std::numeric_limits<double>::infinity();
    m.point(OpenMesh::VertexHandle(9))[0] = -std::numeric_limits<double>::infinity();
    expect_error([&] { vtile::tile(m); }, VT_ERR_NON_FINITE_COORDINATE,
                 "vertex 7 has a coordinate that is NaN, infinite or beyond 1e150 in magnitude (2 such vertices)");
}

TEST(Errors, EmptyMesh) {
    Mesh m;
    expect_error([&] { vtile::tile(m); }, VT_ERR_EMPTY_MESH, "empty mesh");
    m.add_vertex(Mesh::Point(0, 0, 0));
    expect_error([&] { vtile::tile(m); }, VT_ERR_EMPTY_MESH, "1 vertex and 0 triangles");
}

TEST(Errors, BowTieVertex) {
    // OpenMesh holds two triangles that share only a vertex; vtile does not.
    Mesh m;
    for (int i = 0; i < 5; ++i) {
        m.add_vertex(Mesh::Point(float(i), float(i * i % 3), float(i % 2)));
    }
    add_tri(m, 0, 1, 2);
    add_tri(m, 0, 3, 4);
    expect_error([&] { vtile::tile(m); }, VT_ERR_NON_MANIFOLD_VERTEX,
                 "non-manifold vertex 0: its triangles form 2 separate fans");
}

TEST(Errors, DuplicateTriangle) {
    // Two triangles on the same three vertices, opposite orientations: a
    // closed "pillow" for OpenMesh, a duplicate triangle for vtile.
    Mesh m;
    m.add_vertex(Mesh::Point(0, 0, 0));
    m.add_vertex(Mesh::Point(1, 0, 0));
    m.add_vertex(Mesh::Point(0, 1, 0));
    add_tri(m, 0, 1, 2);
    add_tri(m, 0, 2, 1);
    expect_error([&] { vtile::tile(m); }, VT_ERR_DUPLICATE_TRIANGLE,
                 "triangle 1 has the same three vertices as triangle 0");
}

TEST(Errors, DeletedElementsAreRefused) {
    Mesh m = torus(20, 10);
    m.request_face_status();
    m.request_edge_status();
    m.request_vertex_status();
    m.delete_face(OpenMesh::FaceHandle(3), false);
    expect_error([&] { vtile::tile(m); }, VT_ERR_INVALID_ARGUMENT,
                 "face 3 is marked deleted (0 deleted vertices, 1 deleted faces); call "
                 "garbage_collection() first");
    m.garbage_collection();
    EXPECT_NO_THROW(vtile::tile(m));
}

// A mesh whose add_face refuses every face once `budget` faces were added:
// it stands in for OpenMesh refusing a face of a result (a complex edge),
// which a correct result of an orientable input never causes.
struct RefusingMesh : Mesh {
    static inline int budget = -1;  // faces still accepted; -1: all
    OpenMesh::SmartFaceHandle add_face(OpenMesh::VertexHandle a, OpenMesh::VertexHandle b,
                                       OpenMesh::VertexHandle c) {
        if (budget == 0) return OpenMesh::SmartFaceHandle();
        if (budget > 0) --budget;
        return Mesh::add_face(a, b, c);
    }
};

// A refused face is an Error, never a silently smaller mesh; the C handle is
// freed on that path too (AddressSanitizer's leak check).
TEST(Errors, RefusedFaceIsAnErrorNotAHole) {
    RefusingMesh m = torus<RefusingMesh>(30, 12);
    RefusingMesh::budget = 10;
    expect_error([&] { vtile::tile(m); }, VT_ERR_INTERNAL,
                 "OpenMesh refused triangle 10 (");
    RefusingMesh::budget = -1;
    EXPECT_FALSE(has_tile_property(m));
    EXPECT_NO_THROW(vtile::tile(m));
}

// The face-based method (Eck et al.): tiles made of faces, the same OpenMesh
// checks.
TEST(Generated, FaceMethod) {
    for (Mesh m : {torus(40, 16), genus2(4)}) {
        m.request_face_colors();
        vtile::Options o;
        o.method = vtile::Method::Face;
        const auto r = tile_and_check(m, o);
        EXPECT_EQ(r.retriangulated.n_vertices(), m.n_vertices());
        EXPECT_EQ(r.retriangulated.n_faces(), m.n_faces());
    }
}

// ... and its known failure, the paper's point: a strip one triangle wide
// (condition (3) at a vertex whose faces are all seeds already), which the
// vertex-based method tiles.
TEST(Errors, FaceMethodFailsOnAStrip) {
    Mesh strip = grid(40, 1);
    vtile::Options o;
    o.method = vtile::Method::Face;
    expect_error([&] { vtile::tile(strip, o); }, VT_ERR_METHOD_FAILED, "condition (3)");
    EXPECT_FALSE(has_tile_property(strip));
    strip.request_face_colors();
    tile_and_check(strip);
}

TEST(Errors, BadCutRatio) {
    Mesh m = torus(20, 10);
    for (double bad : {-0.5, 1.0, std::numeric_limits<double>::quiet_NaN()}) {
        vtile::Options o;
        o.cut_ratio = bad;
        expect_error([&] { vtile::tile(m, o); }, VT_ERR_INVALID_ARGUMENT, "cut_ratio");
    }
    vtile::Options o;
    o.method = static_cast<vtile::Method>(7);
    expect_error([&] { vtile::tile(m, o); }, VT_ERR_INVALID_ARGUMENT, "method is 7");
}

// ---------------------------------------------------------------------------
// The parametrization and the remesh (Options::remesh_level), checked with
// OpenMesh's topology: F_base * 4^j faces, the input's Euler
// characteristic, boundary loops (walked on halfedges) and components, a
// manifold; every vertex of the input and of the remesh on a base triangle.

// Checks property::base_face and property::base_uv on the first `n`
// vertices of `m`: a base triangle of `base_faces` and (u, v) in it; -1 and
// (0, 0) only for isolated vertices of an input.
template <class M>
void expect_base_points(const M& m, std::size_t base_faces, const char* what) {
    ASSERT_TRUE((OpenMesh::hasProperty<OpenMesh::VertexHandle, int>(m, vtile::property::base_face)))
        << what << " has no " << vtile::property::base_face;
    ASSERT_TRUE((OpenMesh::hasProperty<OpenMesh::VertexHandle, OpenMesh::Vec2d>(
        m, vtile::property::base_uv)))
        << what << " has no " << vtile::property::base_uv;
    auto face = OpenMesh::getProperty<OpenMesh::VertexHandle, int>(const_cast<M&>(m),
                                                                   vtile::property::base_face);
    auto uv = OpenMesh::getProperty<OpenMesh::VertexHandle, OpenMesh::Vec2d>(
        const_cast<M&>(m), vtile::property::base_uv);
    std::size_t bad = 0;
    for (auto v : m.vertices()) {
        const int f = face[v];
        const OpenMesh::Vec2d p = uv[v];
        const bool ok = m.is_isolated(v)
                            ? f == -1
                            : f >= 0 && static_cast<std::size_t>(f) < base_faces && p[0] >= 0 &&
                                  p[1] >= 0 && p[0] + p[1] <= 1.0 + 1e-12 &&
                                  std::isfinite(p[0]) && std::isfinite(p[1]);
        if (!ok && bad++ == 0) {
            ADD_FAILURE() << what << " vertex " << v.idx() << ": base face " << f << " of "
                          << base_faces << ", (u, v) = (" << p[0] << ", " << p[1] << ")";
        }
    }
    EXPECT_EQ(bad, 0u) << what << ": vertices with a base point out of range";
}

// Tiles and remeshes `mesh` at `level` and checks the remesh against the
// input with OpenMesh.
template <class M>
vtile::Result<M> remesh_and_check(M& mesh, std::uint32_t level, vtile::Options options = {}) {
    options.remesh_level = level;
    const Topology in = manifold_topology(mesh, "input");
    OmerrCapture omerr_text;
    vtile::Result<M> r = vtile::tile(mesh, options);
    EXPECT_EQ(omerr_text.text(), "") << "OpenMesh complained while the adapter built its meshes";
    const std::size_t fb = r.base.n_faces();
    std::size_t per_base = 1;
    for (std::uint32_t j = 0; j < level; ++j) per_base *= 4;
    EXPECT_EQ(r.remesh.n_faces(), fb * per_base) << "F_base * 4^" << level;
    const Topology out = manifold_topology(r.remesh, "remesh");
    EXPECT_EQ(out.euler(), in.euler()) << "Euler characteristic";
    EXPECT_EQ(out.boundary_loops, in.boundary_loops) << "boundary loops";
    EXPECT_EQ(out.components, in.components) << "components";
    EXPECT_EQ(static_cast<long>(r.remesh.n_vertices()), out.vertices) << "isolated remesh vertices";
    for (auto v : r.remesh.vertices()) {
        for (int k = 0; k < 3; ++k) EXPECT_TRUE(std::isfinite(r.remesh.point(v)[k]));
    }
    // The base vertices come first, at the seeds.
    EXPECT_GE(r.remesh.n_vertices(), r.base.n_vertices());
    if (r.remesh.n_vertices() < r.base.n_vertices()) return r;
    for (auto v : r.base.vertices()) {
        EXPECT_EQ(r.remesh.point(OpenMesh::VertexHandle(v.idx())), r.base.point(v))
            << "remesh vertex " << v.idx() << " is not at base vertex " << v.idx();
    }
    expect_base_points(mesh, fb, "input");
    expect_base_points(r.remesh, fb, "remesh");
    EXPECT_EQ(r.remesh_measures.flipped, 0u) << "flipped parameter triangles";
    if (options.remesh_measure) {
        EXPECT_GT(r.remesh_measures.rms, 0.0);
        EXPECT_GE(r.remesh_measures.hausdorff, r.remesh_measures.rms);
        EXPECT_LT(r.remesh_measures.hausdorff, 0.5);
        EXPECT_GE(r.remesh_measures.l2_stretch, 1.0 - 1e-9);
    }
    std::cout << "[ info     ] level " << level << ": " << fb << " base triangles, remesh "
              << r.remesh.n_vertices() << " vertices, " << r.remesh.n_faces()
              << " faces, rms " << r.remesh_measures.rms << ", hausdorff "
              << r.remesh_measures.hausdorff << "\n";
    return r;
}

TEST(Remesh, OptionsDefaultsAreTheCOptions) {
    const vtile::Options o;
    const vt_remesh_options c = vt_remesh_options_default();
    EXPECT_EQ(o.remesh_level, 0u);  // 0: no remesh (the C default is 3)
    EXPECT_EQ(o.remesh_max_bytes, c.max_bytes);
    EXPECT_EQ(o.remesh_measure, c.measure == 1);
}

TEST(Remesh, LevelZeroIsNoRemesh) {
    Mesh m = torus(30, 12);
    const auto r = vtile::tile(m);
    EXPECT_EQ(r.remesh.n_vertices(), 0u);
    EXPECT_EQ(r.remesh.n_faces(), 0u);
    EXPECT_FALSE((OpenMesh::hasProperty<OpenMesh::VertexHandle, int>(m, vtile::property::base_face)));
}

TEST(Remesh, TorusLevelsOneToThree) {
    for (std::uint32_t level = 1; level <= 3; ++level) {
        Mesh m = torus(40, 16);
        remesh_and_check(m, level);
    }
}

TEST(Remesh, GridHasOneBoundaryLoop) {
    Mesh m = grid(24, 18);
    remesh_and_check(m, 2);
}

TEST(Remesh, CylinderHasTwoBoundaryLoops) {
    Mesh m = cylinder(32, 20);
    vtile::Options o;
    o.cut_ratio = 0.2;
    remesh_and_check(m, 2, o);
}

TEST(Remesh, GenusTwoSurface) {
    Mesh m = genus2(4);
    vtile::Options o;
    o.target_tiles = 30;
    o.seed = 5;
    remesh_and_check(m, 2, o);
}

TEST(Remesh, TwoComponentsAndAnIsolatedVertex) {
    Mesh m = torus(30, 12);
    const Mesh g = grid(10, 10);
    const int offset = static_cast<int>(m.n_vertices());
    for (auto v : g.vertices()) m.add_vertex(g.point(v) + Mesh::Point(10, 0, 0));
    for (auto f : g.faces()) {
        std::vector<OpenMesh::VertexHandle> vs;
        for (auto v : g.fv_range(f)) vs.push_back(OpenMesh::VertexHandle(v.idx() + offset));
        ASSERT_TRUE(m.add_face(vs).is_valid());
    }
    const auto lonely = m.add_vertex(Mesh::Point(0, 0, 9));
    const auto r = remesh_and_check(m, 2);
    EXPECT_EQ(r.stats.components, 2u);
    auto base_face = OpenMesh::getProperty<OpenMesh::VertexHandle, int>(m, vtile::property::base_face);
    EXPECT_EQ(base_face[lonely], -1);
}

TEST(Remesh, DoublePointsWithoutMeasures) {
    MeshD m = torus<MeshD>(36, 14);
    vtile::Options o;
    o.remesh_measure = false;
    const auto r = remesh_and_check(m, 1, o);
    EXPECT_EQ(r.remesh_measures.rms, 0.0);
}

TEST(Remesh, SameSeedSameRemesh) {
    Mesh a = torus(36, 14), b = torus(36, 14);
    vtile::Options o;
    o.seed = 9;
    o.remesh_level = 2;
    const auto ra = vtile::tile(a, o), rb = vtile::tile(b, o);
    ASSERT_EQ(ra.remesh.n_vertices(), rb.remesh.n_vertices());
    for (auto v : ra.remesh.vertices()) {
        ASSERT_EQ(ra.remesh.point(v), rb.remesh.point(v)) << "vertex " << v.idx();
    }
}

TEST(Remesh, TooLargeLevelIsRefusedAndTheMeshUnchanged) {
    Mesh m = torus(30, 12);
    vtile::Options o;
    o.remesh_level = 20;
    expect_error([&] { vtile::tile(m, o); }, VT_ERR_TOO_LARGE, "remesh level 20 is too large");
    EXPECT_FALSE(has_tile_property(m));
    o.remesh_level = 2;
    o.remesh_max_bytes = 1000;  // far less than a level-2 remesh needs
    expect_error([&] { vtile::tile(m, o); }, VT_ERR_TOO_LARGE, "remesh level 2 is too large");
    EXPECT_FALSE(has_tile_property(m));
    EXPECT_FALSE((OpenMesh::hasProperty<OpenMesh::VertexHandle, int>(m, vtile::property::base_face)));
}

TEST(Remesh, FaceMethodHasNoParametrization) {
    Mesh m = torus(40, 16);
    vtile::Options o;
    o.method = vtile::Method::Face;
    o.remesh_level = 1;
    expect_error([&] { vtile::tile(m, o); }, VT_ERR_UNSUPPORTED, "");
    EXPECT_FALSE(has_tile_property(m));
}

// ---------------------------------------------------------------------------
// The shared meshes, read with OpenMesh::IO.

const fs::path shared_dir = VTILE_SHARED_MESHES_DIR;

std::string test_name(const ::testing::TestParamInfo<std::string>& info) {
    std::string s = info.param;
    for (char& c : s) {
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    }
    return s;
}

// OpenMesh's OFF reader takes no comment lines (which OFF allows): after
// one it reads nothing (OpenMesh 9) or loops over counts it never read
// (OpenMesh 11 under ASan, seen on gc_moebius_tri.off). Such a file is read
// from a copy without its comment lines, in the test's own temporary file.
fs::path readable_by_openmesh(const std::string& name) {
    const fs::path path = shared_dir / name;
    if (path.extension() != ".off") return path;
    std::ifstream in(path);
    std::ostringstream kept;
    bool had_comments = false;
    for (std::string line; std::getline(in, line);) {
        if (!line.empty() && line[0] == '#') {
            had_comments = true;
        } else {
            kept << line << '\n';
        }
    }
    if (!had_comments) return path;
    const fs::path copy = fs::temp_directory_path() /
                          ("vtile-openmesh-test-" + std::to_string(getpid()) + "-" + name);
    std::ofstream(copy) << kept.str();
    return copy;
}

// Reads a shared mesh, or skips the test when ../shared/meshes is absent.
#define LOAD_SHARED_OR_SKIP(mesh, name)                                                      \
    do {                                                                                     \
        if (!fs::is_directory(shared_dir)) {                                                 \
            GTEST_SKIP() << "no shared meshes at " << shared_dir                             \
                         << " (../shared/meshes from the repository root)";                  \
        }                                                                                    \
        ASSERT_TRUE(fs::is_regular_file(shared_dir / (name))) << shared_dir / (name);       \
        const fs::path readable = readable_by_openmesh(name);                                \
        const bool read_ok = OpenMesh::IO::read_mesh(mesh, readable.string());               \
        if (readable != shared_dir / (name)) fs::remove(readable);                           \
        ASSERT_TRUE(read_ok) << "OpenMesh cannot read " << (name);                           \
    } while (0)

// The meshes vtile accepts (manifold; orientable, so OpenMesh holds them).
const std::vector<std::string> good_meshes = {
    "hoppe_mechpart_coarse.ply", "gc_cat_head.obj",        "libigl_3holes.off",
    "hoppe_mechpart.ply",        "libigl_fertility.off",   "ajc_rocker_arm.obj",
    "libigl_beetle.off",         "stanford_bun_zipper.ply", "hoppe_bunny_holefilled.ply",
    "cyberware_horse.ply",
};

class SharedMesh : public ::testing::TestWithParam<std::string> {};

TEST_P(SharedMesh, TopologyWithOpenMesh) {
    Mesh m;
    LOAD_SHARED_OR_SKIP(m, GetParam());
    m.request_vertex_colors();
    vtile::Options o;
    o.seed = 3;
    tile_and_check(m, o);
}

// A PLY file as the vtile command line writes it (binary little endian):
// the vertex element's scalar properties and the faces' vertex lists.
struct Ply {
    std::map<std::string, std::vector<double>> vertex;  // property -> value per vertex
    std::vector<std::vector<std::uint32_t>> faces;
};

// A PLY scalar type: its size and how to read it.
struct PlyType {
    std::size_t size = 0;
    double (*read)(const char*) = nullptr;
};

template <class T>
double ply_read(const char* p) {
    T v;
    std::memcpy(&v, p, sizeof v);  // little endian, as this machine
    return static_cast<double>(v);
}

PlyType ply_type(const std::string& name) {
    static const std::map<std::string, PlyType> types = {
        {"char", {1, ply_read<std::int8_t>}},     {"int8", {1, ply_read<std::int8_t>}},
        {"uchar", {1, ply_read<std::uint8_t>}},   {"uint8", {1, ply_read<std::uint8_t>}},
        {"short", {2, ply_read<std::int16_t>}},   {"int16", {2, ply_read<std::int16_t>}},
        {"ushort", {2, ply_read<std::uint16_t>}}, {"uint16", {2, ply_read<std::uint16_t>}},
        {"int", {4, ply_read<std::int32_t>}},     {"int32", {4, ply_read<std::int32_t>}},
        {"uint", {4, ply_read<std::uint32_t>}},   {"uint32", {4, ply_read<std::uint32_t>}},
        {"float", {4, ply_read<float>}},          {"float32", {4, ply_read<float>}},
        {"double", {8, ply_read<double>}},        {"float64", {8, ply_read<double>}}};
    auto it = types.find(name);
    if (it == types.end()) throw std::runtime_error("ply: unknown type " + name);
    return it->second;
}

Ply read_ply(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("cannot open " + path.string());
    struct Prop {
        std::string name;
        PlyType type, count;  // count: list properties only (size 0 otherwise)
    };
    struct Element {
        std::string name;
        std::size_t count = 0;
        std::vector<Prop> props;
    };
    std::vector<Element> elements;
    std::string line;
    std::getline(in, line);
    if (line != "ply") throw std::runtime_error(path.string() + ": not a PLY file");
    while (std::getline(in, line) && line != "end_header") {
        std::istringstream words(line);
        std::string word;
        words >> word;
        if (word == "format") {
            std::string format;
            words >> format;
            if (format != "binary_little_endian") {
                throw std::runtime_error(path.string() + ": format " + format);
            }
        } else if (word == "element") {
            Element e;
            words >> e.name >> e.count;
            elements.push_back(e);
        } else if (word == "property") {
            if (elements.empty()) throw std::runtime_error(path.string() + ": property first");
            std::string type, count;
            words >> type;
            if (type == "list") words >> count >> type;
            Prop p;
            words >> p.name;
            p.type = ply_type(type);
            if (!count.empty()) p.count = ply_type(count);
            elements.back().props.push_back(p);
        }
    }
    const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::size_t at = 0;
    auto next = [&](const PlyType& type) {
        if (at + type.size > data.size()) throw std::runtime_error(path.string() + ": truncated");
        const double v = type.read(data.data() + at);
        at += type.size;
        return v;
    };
    Ply ply;
    for (const Element& e : elements) {
        std::vector<std::vector<double>*> columns;
        for (const Prop& p : e.props) {
            columns.push_back(e.name == "vertex" ? &ply.vertex[p.name] : nullptr);
            if (columns.back()) columns.back()->reserve(e.count);
        }
        for (std::size_t i = 0; i < e.count; ++i) {
            for (std::size_t k = 0; k < e.props.size(); ++k) {
                const Prop& p = e.props[k];
                if (p.count.size == 0) {
                    const double v = next(p.type);
                    if (columns[k]) columns[k]->push_back(v);
                    continue;
                }
                std::vector<std::uint32_t> list(static_cast<std::size_t>(next(p.count)));
                for (auto& x : list) x = static_cast<std::uint32_t>(next(p.type));
                if (e.name == "face" && p.name == "vertex_indices") ply.faces.push_back(list);
            }
        }
    }
    if (at != data.size()) throw std::runtime_error(path.string() + ": trailing bytes");
    return ply;
}

// A temporary folder, removed at the end of the scope.
struct TempDir {
    fs::path path;
    explicit TempDir(const std::string& tag) {
        path = fs::temp_directory_path() /
               ("vtile-openmesh-test-" + std::to_string(::getpid()) + "-" + tag);
        fs::remove_all(path);
        fs::create_directories(path);
    }
    ~TempDir() {
        std::error_code ignored;
        fs::remove_all(path, ignored);
    }
};

std::string shell_quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

// The tile property of `m` against `want`; a failure names the first
// difference.
template <class M>
std::size_t count_tile_differences(const M& m, const std::vector<double>& want, const char* what) {
    std::size_t diffs = 0;
    int first = -1;
    for (auto v : m.vertices()) {
        const int got = OpenMesh::getProperty<OpenMesh::VertexHandle, int>(
            const_cast<M&>(m), vtile::property::tile)[v];
        if (got != static_cast<int>(want[v.idx()]) && diffs++ == 0) first = v.idx();
    }
    if (diffs > 0) {
        std::cout << "[ info     ] " << what << ": " << diffs << " of " << m.n_vertices()
                  << " vertices have another tile than with the command line; the first is vertex "
                  << first << " (" << want[first] << " with the command line)\n";
    }
    return diffs;
}

// Same file, same options: OpenMesh + the adapter and the vtile command line
// give the same tile to every vertex. `m` is `file` as OpenMesh read it.
//
// OpenMesh stores float coordinates, the command line reads the file's
// decimals as doubles. So the file's mesh is also tiled through the adapter
// with double points taken from the command line's own output (tiles.ply
// holds the positions as it read them): that must always agree exactly. The
// float mesh must agree exactly too when `floats_must_agree` (every file
// whose coordinates are floats, which the shared meshes' are close enough to
// for every tie to break the same way); otherwise its differences are only
// reported.
void expect_same_tiles_as_cli(Mesh& m, const fs::path& file, const fs::path& tmp,
                              bool floats_must_agree = true) {
    struct Run {
        std::uint64_t seed;
        std::uint32_t tiles;
        double cut_ratio;
    };
    for (const Run run : {Run{0, 0, 0.1}, Run{5, 0, 0.1}, Run{2, 40, 0.2}}) {
        SCOPED_TRACE("seed " + std::to_string(run.seed) + ", tiles " + std::to_string(run.tiles) +
                     ", cut ratio " + std::to_string(run.cut_ratio));
        const fs::path out = tmp / ("seed" + std::to_string(run.seed));
        std::ostringstream cmd;
        cmd << shell_quote(VTILE_CLI_PATH) << ' ' << shell_quote(file.string()) << " -o "
            << shell_quote(out.string()) << " --seed " << run.seed << " --tiles " << run.tiles
            << " --cut-ratio " << run.cut_ratio << " --quiet";
        ASSERT_EQ(std::system(cmd.str().c_str()), 0) << cmd.str();
        const Ply ply = read_ply(out / "tiles.ply");

        // The same mesh, read by both: counts, positions up to float
        // rounding, triangles in the same order and rotation.
        ASSERT_EQ(ply.faces.size(), m.n_faces());
        ASSERT_EQ(ply.vertex.at("x").size(), m.n_vertices());
        std::size_t rounded_diffs = 0, face_diffs = 0;
        MeshD d;  // the command line's mesh, double coordinates
        for (auto v : m.vertices()) {
            MeshD::Point p;
            for (int k = 0; k < 3; ++k) {
                p[k] = ply.vertex.at(std::string(1, char('x' + k)))[v.idx()];
                if (static_cast<float>(p[k]) != m.point(v)[k]) ++rounded_diffs;
            }
            d.add_vertex(p);
        }
        for (auto f : m.faces()) {
            std::vector<std::uint32_t> corners;
            for (auto v : m.fv_range(f)) corners.push_back(static_cast<std::uint32_t>(v.idx()));
            if (corners != ply.faces[f.idx()]) ++face_diffs;
            std::vector<OpenMesh::VertexHandle> vs;
            for (auto c : ply.faces[f.idx()]) vs.push_back(OpenMesh::VertexHandle(static_cast<int>(c)));
            ASSERT_TRUE(d.add_face(vs).is_valid()) << "command line triangle " << f.idx();
        }
        EXPECT_EQ(rounded_diffs, 0u) << "coordinates that differ after rounding to float";
        EXPECT_EQ(face_diffs, 0u) << "triangles that differ";

        vtile::Options o;
        o.seed = run.seed;
        o.target_tiles = run.tiles;
        o.cut_ratio = run.cut_ratio;
        const auto& cli_tiles = ply.vertex.at("tile");
        const auto rd = vtile::tile(d, o);
        EXPECT_EQ(rd.stats.verified, 1u);
        EXPECT_EQ(count_tile_differences(d, cli_tiles, "double coordinates"), 0u);
        const auto r = vtile::tile(m, o);
        EXPECT_EQ(r.stats.verified, 1u);
        const std::size_t float_diffs = count_tile_differences(m, cli_tiles, "float coordinates");
        if (floats_must_agree) {
            EXPECT_EQ(float_diffs, 0u);
        }
    }
}

TEST_P(SharedMesh, SameTilesAsCommandLine) {
    Mesh m;
    LOAD_SHARED_OR_SKIP(m, GetParam());
    const TempDir tmp(test_name({GetParam(), 0}));
    expect_same_tiles_as_cli(m, shared_dir / GetParam(), tmp.path);
}

// Generated meshes written by OpenMesh and read back, in files whose
// coordinates are floats: binary PLY, and OBJ text of the genus-2 surface
// (quarters, exact in decimal).
TEST(Generated, SameTilesAsCommandLine) {
    const TempDir tmp("generated");
    const std::vector<std::pair<std::string, Mesh>> meshes = {
        {"genus2.obj", genus2(4)}, {"torus.ply", torus(48, 20)}, {"cylinder.ply", cylinder(32, 20)}};
    for (const auto& [name, generated] : meshes) {
        SCOPED_TRACE(name);
        const fs::path file = tmp.path / name;
        const bool ply = file.extension() == ".ply";
        ASSERT_TRUE(OpenMesh::IO::write_mesh(generated, file.string(),
                                             ply ? OpenMesh::IO::Options::Binary
                                                 : OpenMesh::IO::Options::Default));
        Mesh m;
        ASSERT_TRUE(OpenMesh::IO::read_mesh(m, file.string()));
        expect_same_tiles_as_cli(m, file, tmp.path / (name + ".out"));
    }
}

// The regular torus in OBJ text as OpenMesh writes it (6 decimals): its
// coordinates are not floats, and the torus is full of exact distance ties.
// The command line tiles the decimals as doubles; OpenMesh rounds them to
// floats, and a tie can then break the other way (seen: 1 of 960 vertices
// with seed 0, 90 with seed 2 and 40 tiles, as the difference cascades).
// With the same doubles (MeshD from the command line's output) the adapter
// agrees exactly, so the difference is the input's rounding, not the
// adapter.
TEST(Generated, RoundedTextCoordinatesTieBreaks) {
    const TempDir tmp("rounded");
    const fs::path file = tmp.path / "torus.obj";
    ASSERT_TRUE(OpenMesh::IO::write_mesh(torus(48, 20), file.string()));
    Mesh m;
    ASSERT_TRUE(OpenMesh::IO::read_mesh(m, file.string()));
    expect_same_tiles_as_cli(m, file, tmp.path / "out", /*floats_must_agree=*/false);
}

INSTANTIATE_TEST_SUITE_P(SharedMeshes, SharedMesh, ::testing::ValuesIn(good_meshes), test_name);

// The meshes vtile refuses (non-manifold) and the Möbius strip (which
// OpenMesh cannot hold). OpenMesh's reader changes such files as it reads
// them (it duplicates vertices where a face would make a complex edge, and
// its OFF reader stops at a comment line after the "OFF" line), but keeps
// vertices where several fans meet. Whatever it hands over, the adapter
// either tiles it (and every check passes) or throws vtile::Error with an
// invalid-mesh status naming the element; for non-manifold vertices, the
// vertex vtile names and the count are those of OpenMesh's is_manifold.
class SharedMeshOpenMeshCannotHold : public ::testing::TestWithParam<std::string> {};

TEST_P(SharedMeshOpenMeshCannotHold, TiledOrRefusedCleanly) {
    Mesh m;
    OmerrCapture reading;
    LOAD_SHARED_OR_SKIP(m, GetParam());
    const std::string complaints = reading.text();
    const Topology t = topology(m);
    std::cout << "[ info     ] OpenMesh read " << GetParam() << " as " << m.n_vertices()
              << " vertices, " << m.n_faces() << " faces (" << t.non_manifold_vertices.size()
              << " non-manifold vertices), after "
              << std::count(complaints.begin(), complaints.end(), '\n')
              << " lines of complaints on omerr\n";
    if (m.n_faces() == 0) {
        expect_error([&] { vtile::tile(m); }, VT_ERR_EMPTY_MESH, "empty mesh");
        return;
    }
    if (!t.non_manifold_vertices.empty()) {
        const std::size_t n = t.non_manifold_vertices.size();
        expect_error([&] { vtile::tile(m); }, VT_ERR_NON_MANIFOLD_VERTEX,
                     "non-manifold vertex " + std::to_string(t.non_manifold_vertices[0]) + ":");
        expect_error([&] { vtile::tile(m); }, VT_ERR_NON_MANIFOLD_VERTEX,
                     "(" + std::to_string(n) + (n == 1 ? " non-manifold vertex)" : " non-manifold vertices)"));
        EXPECT_FALSE(has_tile_property(m));
        return;
    }
    try {
        const auto r = tile_and_check(m);
        std::cout << "[ info     ] tiled: " << r.tile_count << " tiles\n";
        // What OpenMesh made of it remeshes with the same topology.
        Mesh again = m;
        remesh_and_check(again, 2);
    } catch (const vtile::Error& e) {
        std::cout << "[ info     ] refused: " << vt_status_str(e.status()) << ": " << e.what()
                  << "\n";
        EXPECT_GE(e.status(), VT_ERR_EMPTY_MESH);
        EXPECT_LE(e.status(), VT_ERR_NON_MANIFOLD_VERTEX);
        const std::string what = e.what();
        EXPECT_TRUE(what.find("vertex ") != std::string::npos ||
                    what.find("edge ") != std::string::npos ||
                    what.find("triangle ") != std::string::npos)
            << "the message names no element: " << what;
        EXPECT_FALSE(has_tile_property(m));
    }
}

INSTANTIATE_TEST_SUITE_P(SharedMeshes, SharedMeshOpenMeshCannotHold,
                         ::testing::Values("ajc_beetle_sutherland.obj", "gc_triple_vierbein.obj",
                                           "gc_hourglass_ico.obj", "ajc_ogre.obj",
                                           "gc_moebius_tri.off"),
                         test_name);

}  // namespace
