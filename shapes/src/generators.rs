//! Mesh generators for tests, the demo and benchmarks.
//!
//! Every generator is deterministic (the same arguments give the same mesh,
//! bit for bit, on every run) and returns a manifold simplicial surface that
//! vtile's validation accepts,
//! with the one documented exception of [`grid_with_holes`] given holes that
//! touch. Orientable results are consistently oriented (closed ones with
//! outward normals, flat ones facing `+z`); unreferenced vertices are never
//! produced. Out-of-range arguments (too few segments, say) are raised to the
//! smallest value that gives a valid mesh, as each function documents.
//!
//! | generator | χ | boundary loops | orientable |
//! |---|---|---|---|
//! | [`icosphere`], [`uv_sphere`], [`tetrahedron`], [`eck_failure`] | 2 | 0 | yes |
//! | [`torus`] | 0 | 0 | yes |
//! | [`genus`]`(g, _)` | 2 − 2g | 0 | yes |
//! | [`disc`], [`strip`], [`single_triangle`] | 1 | 1 | yes |
//! | [`annulus`], [`cylinder`] | 0 | 2 | yes |
//! | [`grid_with_holes`] with h separated holes, [`disc_with_holes`]`(h)` | 1 − h | h + 1 | yes |
//! | [`moebius`] | 0 | 1 | no |
//! | [`klein_bottle`] | 0 | 0 | no |
//! | [`demo`] | −5 (genus 3) | 1 | yes |

use glam::DVec3;
use std::collections::HashMap;
use std::f64::consts::{PI, TAU};
use vtile::{SplitMix64, TriMesh};

/// Joins two closed rings of vertices by a strip of triangles.
///
/// Vertex `k` of a ring of `m` vertices sits at the angle `(k + offset) / m`
/// turns. The strip is oriented so that, seen with `a` inside `b` and angles
/// increasing counter-clockwise, every triangle is counter-clockwise. Each ring
/// needs at least three vertices.
fn join_rings(tris: &mut Vec<[u32; 3]>, a: &[u32], a_off: f64, b: &[u32], b_off: f64) {
    let (m0, m1) = (a.len(), b.len());
    let (mut i, mut j) = (0usize, 0usize);
    while i < m0 || j < m1 {
        let next_a = (i as f64 + 1.0 + a_off) / m0 as f64;
        let next_b = (j as f64 + 1.0 + b_off) / m1 as f64;
        if i < m0 && (j >= m1 || next_a <= next_b) {
            tris.push([a[i % m0], b[j % m1], a[(i + 1) % m0]]);
            i += 1;
        } else {
            tris.push([a[i % m0], b[j % m1], b[(j + 1) % m1]]);
            j += 1;
        }
    }
}

/// Closes a ring by a fan around `centre`, with the orientation of
/// [`join_rings`] for a ring `b` outside the centre.
fn fan_inside(tris: &mut Vec<[u32; 3]>, centre: u32, b: &[u32]) {
    let m = b.len();
    for j in 0..m {
        tris.push([centre, b[j], b[(j + 1) % m]]);
    }
}

/// Closes a ring by a fan around `centre`, with the orientation of
/// [`join_rings`] for a ring `a` inside the centre (the centre is "outermost",
/// as the south pole of a sphere).
fn fan_outside(tris: &mut Vec<[u32; 3]>, a: &[u32], centre: u32) {
    let m = a.len();
    for i in 0..m {
        tris.push([a[i], centre, a[(i + 1) % m]]);
    }
}

/// Pushes a horizontal ring of `m` vertices at height `z` and radius `r`,
/// vertex `k` at `(k + offset) / m` turns, and returns their indices.
fn push_ring(pos: &mut Vec<DVec3>, m: usize, r: f64, z: f64, offset: f64) -> Vec<u32> {
    let first = pos.len() as u32;
    for k in 0..m {
        let t = TAU * (k as f64 + offset) / m as f64;
        pos.push(DVec3::new(r * t.cos(), r * t.sin(), z));
    }
    (first..first + m as u32).collect()
}

/// Drops unreferenced vertices, keeping the order of the others.
fn compact(mesh: TriMesh) -> TriMesh {
    let mut map = vec![u32::MAX; mesh.positions.len()];
    for t in &mesh.triangles {
        for &i in t {
            map[i as usize] = 0;
        }
    }
    let mut positions = Vec::with_capacity(mesh.positions.len());
    for (i, m) in map.iter_mut().enumerate() {
        if *m == 0 {
            *m = positions.len() as u32;
            positions.push(mesh.positions[i]);
        }
    }
    let triangles = mesh
        .triangles
        .iter()
        .map(|t| [map[t[0] as usize], map[t[1] as usize], map[t[2] as usize]])
        .collect();
    TriMesh {
        positions,
        triangles,
    }
}

/// Vertex adjacency lists (sorted, without repeats).
fn adjacency(mesh: &TriMesh) -> Vec<Vec<u32>> {
    let mut adj = vec![Vec::new(); mesh.positions.len()];
    for t in &mesh.triangles {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            adj[a as usize].push(b);
            adj[b as usize].push(a);
        }
    }
    for l in &mut adj {
        l.sort_unstable();
        l.dedup();
    }
    adj
}

/// `iterations` steps of uniform Laplacian smoothing with factor `lambda`.
fn smooth(mesh: &mut TriMesh, iterations: u32, lambda: f64) {
    let adj = adjacency(mesh);
    let mut next = mesh.positions.clone();
    for _ in 0..iterations {
        for (v, l) in adj.iter().enumerate() {
            if l.is_empty() {
                continue;
            }
            let mean = l
                .iter()
                .fold(DVec3::ZERO, |s, &w| s + mesh.positions[w as usize])
                / l.len() as f64;
            next[v] = mesh.positions[v] + lambda * (mean - mesh.positions[v]);
        }
        std::mem::swap(&mut mesh.positions, &mut next);
    }
}

/// A triangulated `nu × nv` grid of cells on vertex indices given by `index(i, j)`
/// for `i ∈ 0..=nu`, `j ∈ 0..=nv`. Each cell is split along its `(i, j)`–`(i+1, j+1)`
/// diagonal; cells for which `keep(i, j)` is false are skipped. Seen with `i`
/// along `+x` and `j` along `+y`, triangles are counter-clockwise.
fn grid_triangles(
    nu: u32,
    nv: u32,
    index: impl Fn(u32, u32) -> u32,
    keep: impl Fn(u32, u32) -> bool,
) -> Vec<[u32; 3]> {
    let mut tris = Vec::with_capacity(2 * nu as usize * nv as usize);
    for j in 0..nv {
        for i in 0..nu {
            if !keep(i, j) {
                continue;
            }
            let (p00, p10, p11, p01) = (
                index(i, j),
                index(i + 1, j),
                index(i + 1, j + 1),
                index(i, j + 1),
            );
            tris.push([p00, p10, p11]);
            tris.push([p00, p11, p01]);
        }
    }
    tris
}

/// The unit sphere as a subdivided icosahedron: `20 · 4^subdivisions`
/// triangles, `10 · 4^subdivisions + 2` vertices (all of valence 6 but the 12
/// of valence 5), outward oriented.
///
/// Each subdivision splits every triangle into four at its edge midpoints and
/// projects the new vertices onto the sphere. Subdivision 7 already has
/// 327,680 triangles.
pub fn icosphere(subdivisions: u32) -> TriMesh {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let mut positions: Vec<DVec3> = [
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ]
    .iter()
    .map(|p| DVec3::from_array(*p).normalize())
    .collect();
    let mut triangles: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..subdivisions {
        let mut mid: HashMap<(u32, u32), u32> = HashMap::with_capacity(triangles.len() * 3 / 2);
        let mut next = Vec::with_capacity(triangles.len() * 4);
        let mut midpoint = |a: u32, b: u32, positions: &mut Vec<DVec3>| -> u32 {
            let key = (a.min(b), a.max(b));
            *mid.entry(key).or_insert_with(|| {
                let p = (positions[a as usize] + positions[b as usize]).normalize();
                positions.push(p);
                positions.len() as u32 - 1
            })
        };
        for &[a, b, c] in &triangles {
            let ab = midpoint(a, b, &mut positions);
            let bc = midpoint(b, c, &mut positions);
            let ca = midpoint(c, a, &mut positions);
            next.push([a, ab, ca]);
            next.push([b, bc, ab]);
            next.push([c, ca, bc]);
            next.push([ab, bc, ca]);
        }
        triangles = next;
    }
    TriMesh {
        positions,
        triangles,
    }
}

/// The unit sphere as a latitude–longitude grid with a vertex at each pole.
///
/// `rings` is the number of latitude bands (at least 2) and `segments` the
/// number of meridians (at least 3): `2 + (rings − 1) · segments` vertices,
/// `2 · segments · (rings − 1)` triangles, the two poles of valence
/// `segments`. Outward oriented.
pub fn uv_sphere(rings: u32, segments: u32) -> TriMesh {
    let rings = rings.max(2) as usize;
    let segments = segments.max(3) as usize;
    let mut positions = vec![DVec3::Z];
    let mut triangles = Vec::with_capacity(2 * segments * (rings - 1));
    let mut prev: Vec<u32> = Vec::new();
    for k in 1..rings {
        let theta = PI * k as f64 / rings as f64;
        let ring = push_ring(&mut positions, segments, theta.sin(), theta.cos(), 0.0);
        if k == 1 {
            fan_inside(&mut triangles, 0, &ring);
        } else {
            join_rings(&mut triangles, &prev, 0.0, &ring, 0.0);
        }
        prev = ring;
    }
    positions.push(-DVec3::Z);
    fan_outside(&mut triangles, &prev, positions.len() as u32 - 1);
    TriMesh {
        positions,
        triangles,
    }
}

/// A torus around the `z` axis: `major_segments` steps around the axis (at
/// least 3) times `minor_segments` around the tube (at least 3), each grid cell
/// split into two triangles. Outward oriented.
pub fn torus(
    major_segments: u32,
    minor_segments: u32,
    major_radius: f64,
    minor_radius: f64,
) -> TriMesh {
    let nu = major_segments.max(3);
    let nv = minor_segments.max(3);
    let mut positions = Vec::with_capacity((nu * nv) as usize);
    for i in 0..nu {
        let u = TAU * i as f64 / nu as f64;
        for j in 0..nv {
            let v = TAU * j as f64 / nv as f64;
            let r = major_radius + minor_radius * v.cos();
            positions.push(DVec3::new(r * u.cos(), r * u.sin(), minor_radius * v.sin()));
        }
    }
    let triangles = grid_triangles(nu, nv, |i, j| (i % nu) * nv + j % nv, |_, _| true);
    TriMesh {
        positions,
        triangles,
    }
}

/// The boundary surface of the voxel set of [`genus`], before smoothing, in
/// lattice units (`resolution` per voxel).
fn voxel_surface(filled: &dyn Fn(i32, i32, i32) -> bool, dims: [i32; 3], res: i32) -> TriMesh {
    // (normal axis, sign, tangent a, tangent b) with a × b = sign · normal.
    const DIRS: [(usize, i32, usize, usize); 6] = [
        (0, 1, 1, 2),
        (0, -1, 2, 1),
        (1, 1, 2, 0),
        (1, -1, 0, 2),
        (2, 1, 0, 1),
        (2, -1, 1, 0),
    ];
    let mut index: HashMap<[i32; 3], u32> = HashMap::new();
    let mut positions = Vec::new();
    let mut triangles = Vec::new();
    let mut vertex = |p: [i32; 3], positions: &mut Vec<DVec3>| -> u32 {
        *index.entry(p).or_insert_with(|| {
            positions.push(DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64));
            positions.len() as u32 - 1
        })
    };
    for z in 0..dims[2] {
        for y in 0..dims[1] {
            for x in 0..dims[0] {
                if !filled(x, y, z) {
                    continue;
                }
                let voxel = [x, y, z];
                for &(n, sign, a, b) in &DIRS {
                    let mut nb = voxel;
                    nb[n] += sign;
                    if filled(nb[0], nb[1], nb[2]) {
                        continue;
                    }
                    let mut origin = [x * res, y * res, z * res];
                    if sign > 0 {
                        origin[n] += res;
                    }
                    let at = |i: i32, j: i32| {
                        let mut p = origin;
                        p[a] += i;
                        p[b] += j;
                        p
                    };
                    for j in 0..res {
                        for i in 0..res {
                            let p00 = vertex(at(i, j), &mut positions);
                            let p10 = vertex(at(i + 1, j), &mut positions);
                            let p11 = vertex(at(i + 1, j + 1), &mut positions);
                            let p01 = vertex(at(i, j + 1), &mut positions);
                            triangles.push([p00, p10, p11]);
                            triangles.push([p00, p11, p01]);
                        }
                    }
                }
            }
        }
    }
    TriMesh {
        positions,
        triangles,
    }
}

/// A closed orientable surface of genus `g`: the boundary of a slab of unit
/// voxels, `2g + 1` long, 3 wide and 1 thick, with the `g` voxels `(2i + 1, 1)`
/// removed as square through-holes (so every hole is surrounded by solid
/// voxels and no two voxels meet only along an edge or at a corner). Each voxel
/// face is a `resolution × resolution` grid (at least 1) of quads split into
/// two triangles: `2 · resolution² · (18g + 14)` triangles.
///
/// The surface is then lightly smoothed (`resolution` steps of uniform
/// Laplacian smoothing with factor ½), which rounds the voxel edges and corners
/// over a few grid steps and leaves the flat parts flat. It is centred on the
/// origin, outward oriented, and spans about `(2g + 1) × 3 × 1`.
/// `genus(0, _)` is a rounded `1 × 3 × 1` box.
pub fn genus(g: u32, resolution: u32) -> TriMesh {
    let res = resolution.max(1) as i32;
    let g = g as i32;
    let dims = [2 * g + 1, 3, 1];
    let filled = |x: i32, y: i32, z: i32| -> bool {
        if x < 0 || y < 0 || z < 0 || x >= dims[0] || y >= dims[1] || z >= dims[2] {
            return false;
        }
        !(y == 1 && x % 2 == 1)
    };
    let mut mesh = voxel_surface(&filled, dims, res);
    let centre = DVec3::new(dims[0] as f64, dims[1] as f64, dims[2] as f64) / 2.0;
    for p in &mut mesh.positions {
        *p = *p / res as f64 - centre;
    }
    smooth(&mut mesh, res as u32, 0.5);
    mesh
}

/// A flat unit disc in the `z = 0` plane, facing `+z`: a centre vertex and
/// `rings` concentric circles (at least 1) at radii `k / rings`, the outer one
/// with `segments` vertices (at least 3) and circle `k` with
/// `max(3, round(segments · k / rings))`, so triangles stay well shaped.
/// One boundary loop (the outer circle).
pub fn disc(rings: u32, segments: u32) -> TriMesh {
    let rings = rings.max(1);
    let segments = segments.max(3);
    let mut positions = vec![DVec3::ZERO];
    let mut triangles = Vec::new();
    let mut prev: Vec<u32> = Vec::new();
    for k in 1..=rings {
        let r = k as f64 / rings as f64;
        let m = ((segments as f64 * r).round() as usize).max(3);
        let ring = push_ring(&mut positions, m, r, 0.0, 0.0);
        if k == 1 {
            fan_inside(&mut triangles, 0, &ring);
        } else {
            join_rings(&mut triangles, &prev, 0.0, &ring, 0.0);
        }
        prev = ring;
    }
    TriMesh {
        positions,
        triangles,
    }
}

/// A flat annulus in the `z = 0` plane, facing `+z`, between radii `inner`
/// and `outer`: `rings + 1` concentric circles (`rings` at least 1), the outer
/// one with `segments` vertices (at least 3) and the others with
/// `max(3, round(segments · r / outer))`. Two boundary loops.
///
/// The radii are taken as absolute values and swapped if `inner > outer`; an
/// inner radius of zero (or equal radii) is raised to give a proper annulus.
pub fn annulus(rings: u32, segments: u32, inner: f64, outer: f64) -> TriMesh {
    let rings = rings.max(1);
    let segments = segments.max(3);
    let (mut r0, mut r1) = (inner.abs().min(outer.abs()), inner.abs().max(outer.abs()));
    if !r1.is_finite() || r1 <= 0.0 {
        r1 = 1.0;
    }
    if r0.is_nan() || r0 <= 0.0 || r0 >= r1 {
        r0 = 0.5 * r1;
    }
    let mut positions = Vec::new();
    let mut triangles = Vec::new();
    let mut prev: Vec<u32> = Vec::new();
    for k in 0..=rings {
        let r = r0 + (r1 - r0) * k as f64 / rings as f64;
        let m = ((segments as f64 * r / r1).round() as usize).max(3);
        let ring = push_ring(&mut positions, m, r, 0.0, 0.0);
        if k > 0 {
            join_rings(&mut triangles, &prev, 0.0, &ring, 0.0);
        }
        prev = ring;
    }
    TriMesh {
        positions,
        triangles,
    }
}

/// A flat grid of `nx × ny` square cells (each at least 1, each cell two
/// triangles) in the `z = 0` plane, facing `+z`, scaled so that its longer
/// side has length 1, with the cells listed in `holes` (as `(column, row)`,
/// out-of-range entries ignored) left out.
///
/// For the result to be a disc with one hole per listed cell (Euler
/// characteristic `1 − h`, `h + 1` boundary loops), holes must be *separated*:
/// no hole in the first or last row or column, and no two holes sharing an
/// edge or a corner (their columns or rows differ by at least 2). This is
/// not checked: holes that touch diagonally make bow-tie vertices (a
/// non-manifold mesh, refused by
/// vtile's validation), and
/// holes that share an edge or reach the border merge; the mesh is returned
/// anyway. Vertices left in no triangle are dropped.
pub fn grid_with_holes(nx: u32, ny: u32, holes: &[(u32, u32)]) -> TriMesh {
    let nx = nx.max(1);
    let ny = ny.max(1);
    let scale = 1.0 / nx.max(ny) as f64;
    let mut removed = vec![false; (nx * ny) as usize];
    for &(i, j) in holes {
        if i < nx && j < ny {
            removed[(j * nx + i) as usize] = true;
        }
    }
    let mut positions = Vec::with_capacity(((nx + 1) * (ny + 1)) as usize);
    for j in 0..=ny {
        for i in 0..=nx {
            positions.push(DVec3::new(i as f64 * scale, j as f64 * scale, 0.0));
        }
    }
    let triangles = grid_triangles(
        nx,
        ny,
        |i, j| j * (nx + 1) + i,
        |i, j| !removed[(j * nx + i) as usize],
    );
    compact(TriMesh {
        positions,
        triangles,
    })
}

/// A flat square grid with `n` separated single-cell holes laid out
/// automatically: the holes sit on a `k × rows` lattice (`k = ⌈√n⌉`,
/// `rows = ⌈n / k⌉`, filled row by row) with a pitch of 3 cells and a margin
/// of 2 cells, in a grid of `(3k + 2) × (3 · rows + 2)` cells (see
/// [`grid_with_holes`]). Euler characteristic `1 − n`, `n + 1` boundary loops;
/// `disc_with_holes(0)` is a plain `5 × 5` grid.
pub fn disc_with_holes(n: u32) -> TriMesh {
    let mut k = ((n as f64).sqrt() as u32).max(1);
    while (k as u64) * (k as u64) < n as u64 {
        k += 1;
    }
    let rows = n.div_ceil(k).max(1);
    let holes: Vec<(u32, u32)> = (0..n).map(|h| (2 + 3 * (h % k), 2 + 3 * (h / k))).collect();
    grid_with_holes(3 * k + 2, 3 * rows + 2, &holes)
}

/// An open cylinder of radius 1 around the `z` axis: `segments` vertices
/// around (at least 3) and `rows` rows of cells (at least 1) of height
/// `2π / segments`, so the cells are square; each cell two triangles. Facing
/// outwards; two boundary loops.
pub fn cylinder(segments: u32, rows: u32) -> TriMesh {
    let nu = segments.max(3);
    let nv = rows.max(1);
    let h = TAU / nu as f64;
    let mut positions = Vec::with_capacity((nu * (nv + 1)) as usize);
    for j in 0..=nv {
        for i in 0..nu {
            let u = TAU * i as f64 / nu as f64;
            positions.push(DVec3::new(u.cos(), u.sin(), j as f64 * h));
        }
    }
    let triangles = grid_triangles(nu, nv, |i, j| j * nu + i % nu, |_, _| true);
    TriMesh {
        positions,
        triangles,
    }
}

/// A long thin flat strip of `length_cells × width_cells` square cells (each
/// at least 1), i.e. [`grid_with_holes`] without holes: length 1 along `x`,
/// width `width_cells / length_cells` along `y` (when `length_cells` is the
/// larger). One boundary loop.
pub fn strip(length_cells: u32, width_cells: u32) -> TriMesh {
    grid_with_holes(length_cells, width_cells, &[])
}

/// A Möbius strip: a grid of `segments` cells around (at least 3) by
/// `width_cells` across (at least 1), whose last column is glued to the first
/// with a half twist (vertex `(segments, j)` is vertex `(0, width_cells − j)`).
/// Positions from the usual parametrisation with centre radius 1 and width 1,
/// `((1 + t cos(u/2)) cos u, (1 + t cos(u/2)) sin u, t sin(u/2))`.
/// Non-orientable, Euler characteristic 0, one boundary loop of
/// `2 · segments` edges.
pub fn moebius(segments: u32, width_cells: u32) -> TriMesh {
    let nu = segments.max(3);
    let w = width_cells.max(1);
    let mut positions = Vec::with_capacity((nu * (w + 1)) as usize);
    for i in 0..nu {
        let u = TAU * i as f64 / nu as f64;
        for j in 0..=w {
            let t = j as f64 / w as f64 - 0.5;
            let r = 1.0 + t * (u / 2.0).cos();
            positions.push(DVec3::new(r * u.cos(), r * u.sin(), t * (u / 2.0).sin()));
        }
    }
    let index = |i: u32, j: u32| {
        if i == nu {
            w - j
        } else {
            i * (w + 1) + j
        }
    };
    let triangles = grid_triangles(nu, w, index, |_, _| true);
    TriMesh {
        positions,
        triangles,
    }
}

/// A Klein bottle: a `u_segments × v_segments` grid (each at least 3), cells
/// split into two triangles, periodic in `v` and glued in `u` with a flip
/// (`(2π, v)` is `(0, −v)`), at the positions of the figure-8 immersion
/// `((2 + cos(u/2) sin v − sin(u/2) sin 2v) cos u, (… ) sin u,
/// sin(u/2) sin v + cos(u/2) sin 2v)`.
///
/// Closed, non-orientable, Euler characteristic 0. The immersion crosses
/// itself along a circle (only the combinatorics is a manifold); the `v`
/// samples are placed (shifted by half a step when `v_segments` is even) so
/// that no two vertices coincide.
pub fn klein_bottle(u_segments: u32, v_segments: u32) -> TriMesh {
    let nu = u_segments.max(3);
    let nv = v_segments.max(3);
    // Sample v at (j + off) / nv turns; the flip maps sample j to
    // (nv − j − 2·off) mod nv.
    let even = nv % 2 == 0;
    let off = if even { 0.5 } else { 0.0 };
    let mut positions = Vec::with_capacity((nu * nv) as usize);
    for i in 0..nu {
        let u = TAU * i as f64 / nu as f64;
        let (cu, su) = ((u / 2.0).cos(), (u / 2.0).sin());
        for j in 0..nv {
            let v = TAU * (j as f64 + off) / nv as f64;
            let r = 2.0 + cu * v.sin() - su * (2.0 * v).sin();
            positions.push(DVec3::new(
                r * u.cos(),
                r * u.sin(),
                su * v.sin() + cu * (2.0 * v).sin(),
            ));
        }
    }
    let flip = |j: u32| {
        if even {
            nv - 1 - j
        } else {
            (nv - j) % nv
        }
    };
    let index = |i: u32, j: u32| {
        let j = j % nv;
        if i == nu {
            flip(j)
        } else {
            i * nv + j
        }
    };
    let triangles = grid_triangles(nu, nv, index, |_, _| true);
    TriMesh {
        positions,
        triangles,
    }
}

/// One equilateral triangle with unit sides in the `z = 0` plane, facing `+z`.
pub fn single_triangle() -> TriMesh {
    TriMesh::from_f64(
        &[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.5, 0.75f64.sqrt(), 0.0]],
        &[[0, 1, 2]],
    )
}

/// A regular tetrahedron inscribed in the unit sphere, outward oriented.
pub fn tetrahedron() -> TriMesh {
    let s = 1.0 / 3f64.sqrt();
    TriMesh::from_f64(
        &[[s, s, s], [s, -s, -s], [-s, s, -s], [-s, -s, s]],
        &[[0, 2, 3], [0, 3, 1], [0, 1, 2], [1, 3, 2]],
    )
}

/// Valence of the apex of [`eck_failure`].
const ECK_VALENCE: usize = 16;

/// The failure case of the face-based tiling of Eck et al.: a small closed
/// mesh (a sphere topologically, 40 vertices, 76 triangles) with an "umbrella"
/// on top, an apex vertex of valence 16 whose incident faces are long thin
/// triangles (apex angle 22.5°, legs about 2.6 times their base).
///
/// Growing tiles of faces from seed faces, a tile must be a disc and the tiles
/// must meet properly at every vertex; around such a vertex every incident
/// face ends up having to be a seed of its own, so the face-based method needs
/// at least as many tiles as the apex has faces, where a vertex-based tiling
/// puts the whole umbrella in one tile.
///
/// Below the umbrella's rim (16 vertices at radius 1, `z = 0`) come a second
/// ring of 16 (`z = −0.4`, shifted half a step), a ring of 6 (radius 0.6,
/// `z = −0.8`) and a bottom vertex of valence 6 at `z = −1`; the apex is at
/// `z = 0.25`. Outward oriented.
pub fn eck_failure() -> TriMesh {
    let n = ECK_VALENCE;
    let mut positions = vec![DVec3::new(0.0, 0.0, 0.25)];
    let mut triangles = Vec::new();
    let rim = push_ring(&mut positions, n, 1.0, 0.0, 0.0);
    let lower = push_ring(&mut positions, n, 1.0, -0.4, 0.5);
    let small = push_ring(&mut positions, 6, 0.6, -0.8, 0.0);
    positions.push(DVec3::new(0.0, 0.0, -1.0));
    let bottom = positions.len() as u32 - 1;
    fan_inside(&mut triangles, 0, &rim);
    join_rings(&mut triangles, &rim, 0.0, &lower, 0.5);
    join_rings(&mut triangles, &lower, 0.5, &small, 0.0);
    fan_outside(&mut triangles, &small, bottom);
    TriMesh {
        positions,
        triangles,
    }
}

/// Mean length of the undirected edges of `mesh` (0 without edges).
fn mean_edge_length(mesh: &TriMesh) -> f64 {
    let mut edges: Vec<(u32, u32)> = mesh
        .triangles
        .iter()
        .flat_map(|t| (0..3).map(move |k| (t[k], t[(k + 1) % 3])))
        .map(|(a, b)| (a.min(b), a.max(b)))
        .collect();
    edges.sort_unstable();
    edges.dedup();
    if edges.is_empty() {
        return 0.0;
    }
    edges
        .iter()
        .map(|&(a, b)| mesh.positions[a as usize].distance(mesh.positions[b as usize]))
        .sum::<f64>()
        / edges.len() as f64
}

/// `mesh` with every vertex moved by a pseudo-random offset, uniform in the
/// ball of radius `amount` times the mean edge length; same triangles.
///
/// Deterministic: the offsets come from a SplitMix64 stream seeded by `seed`
/// and drawn vertex by vertex in index order. Moves in all three dimensions,
/// so flat meshes leave their plane. Amounts well below ½ keep triangles of
/// well-shaped meshes from folding over.
pub fn jitter(mesh: &TriMesh, amount: f64, seed: u64) -> TriMesh {
    let scale = amount * mean_edge_length(mesh);
    let mut rng = SplitMix64(seed);
    let positions = mesh
        .positions
        .iter()
        .map(|&p| loop {
            let d = DVec3::new(rng.next_signed(), rng.next_signed(), rng.next_signed());
            if d.length_squared() <= 1.0 {
                break p + scale * d;
            }
        })
        .collect();
    TriMesh {
        positions,
        triangles: mesh.triangles.clone(),
    }
}

/// Genus of [`demo`].
pub const DEMO_GENUS: u32 = 3;
/// Number of boundary loops of [`demo`].
pub const DEMO_BOUNDARY_LOOPS: u32 = 1;

/// The command line tool's built-in demo mesh: a surface of genus 3 with one
/// boundary loop (Euler characteristic `2 − 2·3 − 1 = −5`), 19,488 triangles.
///
/// It is [`genus`]`(3, 12)` — a rounded `7 × 3 × 1` slab with three square
/// through-holes — with a hexagonal opening of about a third of a unit across
/// cut into the top face at one end: the 96 faces touching a vertex within 3
/// edges of the centre of the top of the end voxel beside the first hole
/// (9,751 vertices remain). Outward oriented.
pub fn demo() -> TriMesh {
    let res = 12u32;
    let mesh = genus(DEMO_GENUS, res);
    // The top face of voxel (0, 1) is flat and a regular grid; find the vertex
    // at its centre: lattice (res/2, 3·res/2, res) before centring.
    let target = DVec3::new(0.5 - 3.5, 0.0, 0.5);
    let centre = mesh
        .positions
        .iter()
        .enumerate()
        .min_by(|a, b| {
            a.1.distance_squared(target)
                .total_cmp(&b.1.distance_squared(target))
        })
        .map(|(i, _)| i)
        .unwrap_or(0);
    // Vertices within 3 edges of the centre; their faces are removed.
    let adj = adjacency(&mesh);
    let mut dist = vec![u32::MAX; mesh.positions.len()];
    dist[centre] = 0;
    let mut queue = std::collections::VecDeque::from([centre]);
    while let Some(v) = queue.pop_front() {
        if dist[v] == 3 {
            continue;
        }
        for &w in &adj[v] {
            if dist[w as usize] == u32::MAX {
                dist[w as usize] = dist[v] + 1;
                queue.push_back(w as usize);
            }
        }
    }
    let triangles = mesh
        .triangles
        .iter()
        .copied()
        .filter(|t| t.iter().all(|&i| dist[i as usize] == u32::MAX))
        .collect();
    compact(TriMesh {
        positions: mesh.positions,
        triangles,
    })
}

/// 4-to-1 midpoint subdivision: every triangle split into four at its edge
/// midpoints (positions unsmoothed). Topology is kept; for large benchmarks
/// from real meshes.
pub fn subdivide_midpoint(mesh: &TriMesh) -> TriMesh {
    let mut positions = mesh.positions.clone();
    let mut mid: HashMap<(u32, u32), u32> = HashMap::with_capacity(mesh.triangles.len() * 3 / 2);
    let mut triangles = Vec::with_capacity(mesh.triangles.len() * 4);
    for t in &mesh.triangles {
        let mut m = [0u32; 3];
        for i in 0..3 {
            let (a, b) = (t[i], t[(i + 1) % 3]);
            let key = (a.min(b), a.max(b));
            m[i] = *mid.entry(key).or_insert_with(|| {
                positions.push((mesh.positions[a as usize] + mesh.positions[b as usize]) * 0.5);
                (positions.len() - 1) as u32
            });
        }
        triangles.push([t[0], m[0], m[2]]);
        triangles.push([t[1], m[1], m[0]]);
        triangles.push([t[2], m[2], m[1]]);
        triangles.push(m);
    }
    TriMesh {
        positions,
        triangles,
    }
}

/// A surface like a raw laser scan, for benchmarks: a wavy height field of
/// `cells × cells` square cells (two triangles each; at least 8) with `holes`
/// small square holes (2 to 4 cells across) and `parts` small floating parts
/// above it, every third an open patch (a jittered `3 × 3` grid, one boundary
/// loop), the others closed (a jittered [`icosphere`]`(1)`). Heights and the
/// parts' placement come from a SplitMix64 stream seeded by `seed`.
///
/// Holes sit one per block of a `k × k` lattice (`k = ⌈√holes⌉`) at a random
/// place inside their block, at least one cell from its edges, so no two
/// touch and none reaches the border: as long as every block is at least 6
/// cells across (`cells ≥ 6k`), the terrain is a disc with `holes` holes.
/// Holes that do not fit are left out. Components `1 + parts`, boundary loops
/// `1 + holes + ⌈parts / 3⌉` (when all holes fit). `scan_like(708, 400, 150, 1)`
/// has about a million triangles.
pub fn scan_like(cells: u32, holes: u32, parts: u32, seed: u64) -> TriMesh {
    let n = cells.max(8);
    let mut rng = SplitMix64(seed);
    let mut k = ((holes as f64).sqrt() as u32).max(1);
    while k * k < holes {
        k += 1;
    }
    let block = n / k;
    let mut removed = vec![false; (n * n) as usize];
    if block >= 6 {
        for h in 0..holes {
            let (bi, bj) = (h % k, h / k);
            let side = 2 + rng.below(3) as u32;
            let room = block - side - 2; // at least one free cell on each side
            let i0 = bi * block + 1 + rng.below(room as usize) as u32;
            let j0 = bj * block + 1 + rng.below(room as usize) as u32;
            for j in j0..j0 + side {
                for i in i0..i0 + side {
                    removed[(j * n + i) as usize] = true;
                }
            }
        }
    }
    let h = 1.0 / n as f64;
    let mut positions = Vec::with_capacity(((n + 1) * (n + 1)) as usize);
    for j in 0..=n {
        for i in 0..=n {
            let (x, y) = (i as f64 * h, j as f64 * h);
            let z = 0.05 * (7.0 * x).sin() * (5.0 * y).cos() + 0.2 * h * rng.next_signed();
            positions.push(DVec3::new(x, y, z));
        }
    }
    let mut triangles = grid_triangles(
        n,
        n,
        |i, j| j * (n + 1) + i,
        |i, j| !removed[(j * n + i) as usize],
    );
    let ball = jitter(&icosphere(1), 0.1, seed ^ 0x5eed);
    let patch = strip(3, 3);
    for p in 0..parts {
        let centre = DVec3::new(
            0.5 + 0.45 * rng.next_signed(),
            0.5 + 0.45 * rng.next_signed(),
            0.2 + 0.1 * rng.next_signed(),
        );
        let size = 0.004 + 0.004 * (rng.next_signed() + 1.0);
        let part = if p % 3 == 2 { &patch } else { &ball };
        let first = positions.len() as u32;
        for q in &part.positions {
            let d = DVec3::new(rng.next_signed(), rng.next_signed(), rng.next_signed());
            positions.push(centre + size * (*q + 0.05 * d));
        }
        triangles.extend(part.triangles.iter().map(|t| t.map(|i| i + first)));
    }
    compact(TriMesh {
        positions,
        triangles,
    })
}

/// A closed double cone: a ring of `ring` vertices (at least 3) on the unit
/// circle joined to two poles at `z = ±1`, each pole of valence `ring`;
/// `2 · ring` triangles, outward oriented. The poles are vertices 0 and 1, so
/// every ring vertex's edges to them are numbered from the pole: the worst
/// case for anything that searches a one-ring linearly.
pub fn double_cone(ring: u32) -> TriMesh {
    let m = ring.max(3) as usize;
    let mut positions = vec![DVec3::new(0.0, 0.0, 1.0), DVec3::new(0.0, 0.0, -1.0)];
    let r = push_ring(&mut positions, m, 1.0, 0.0, 0.0);
    let mut triangles = Vec::with_capacity(2 * m);
    fan_inside(&mut triangles, 0, &r);
    fan_outside(&mut triangles, &r, 1);
    TriMesh {
        positions,
        triangles,
    }
}

/// `count` separate triangles (an unwelded triangle soup, as STL files give):
/// `3 · count` vertices, `count` components, each a disc with one boundary
/// loop, scattered in the unit cube by a SplitMix64 stream seeded by `seed`.
pub fn triangle_soup(count: u32, seed: u64) -> TriMesh {
    let mut rng = SplitMix64(seed);
    let mut positions = Vec::with_capacity(3 * count as usize);
    let mut triangles = Vec::with_capacity(count as usize);
    let size = 0.5 / (count.max(1) as f64).cbrt();
    for t in 0..count {
        let base = DVec3::new(rng.next_signed(), rng.next_signed(), rng.next_signed());
        positions.push(base);
        positions.push(base + DVec3::new(size * (1.0 + 0.5 * rng.next_signed()), 0.0, 0.0));
        positions.push(base + DVec3::new(0.0, size * (1.0 + 0.5 * rng.next_signed()), size * 0.3));
        triangles.push([3 * t, 3 * t + 1, 3 * t + 2]);
    }
    TriMesh {
        positions,
        triangles,
    }
}
