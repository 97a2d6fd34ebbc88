//! The independent verifier: checks a [`Tiling`] from its outputs alone (the
//! tile of each vertex, the seeds, the retriangulated mesh with its face tiles,
//! the base mesh), never from the tiler's bookkeeping. Every test of the tiler
//! and every CLI run calls it.
//!
//! Checked:
//! - the outputs agree in size and with each other, and the retriangulated
//!   mesh starts with the input vertices, unmoved, with the same topology;
//! - in the retriangulated mesh every tile is a topological disk: connected,
//!   Euler characteristic 1, one boundary loop, no pinched vertex;
//! - at most three tiles meet at a point inside the mesh, two on its boundary;
//! - two tiles share at most one cut, and every cut is an arc with two ends;
//! - a tile touching the mesh boundary does so along one arc that holds its seed;
//! - the base mesh is a manifold simplicial surface whose components have the
//!   same Euler characteristics, boundary loops and orientability as the input's;
//! - condition (5), when enabled: the count of failures matches the reported one.

use crate::connectivity::Connectivity;
use crate::ids::{TileId, VertexId};
use crate::mesh::TriMesh;
use crate::tiling::{Method, Seeds, Tiling, TriplePoints};
use crate::topology;
use crate::validate::validate;

/// What [`verify`] found.
#[derive(Debug, Default, Clone)]
pub struct Report {
    /// Every failed check, as a sentence naming the elements.
    pub failures: Vec<String>,
    /// Number of tiles.
    pub tiles: usize,
    /// Number of cuts.
    pub cuts: usize,
    /// Condition (5) failures found (clear ones; see [`Report::cut_ratio_borderline`]).
    pub cut_ratio_violations: usize,
    /// Condition (5) cases within rounding of the threshold.
    pub cut_ratio_borderline: usize,
}

impl Report {
    /// Whether every check passed.
    pub fn is_ok(&self) -> bool {
        self.failures.is_empty()
    }
    fn fail(&mut self, msg: String) {
        if self.failures.len() < 50 {
            self.failures.push(msg);
        }
    }
}

impl std::fmt::Display for Report {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.is_ok() {
            write!(f, "verified: {} tiles, {} cuts", self.tiles, self.cuts)
        } else {
            write!(f, "verification failed: {}", self.failures.join("; "))
        }
    }
}

struct UnionFind(Vec<u32>);
impl UnionFind {
    fn new(n: usize) -> Self {
        UnionFind((0..n as u32).collect())
    }
    fn find(&mut self, mut x: u32) -> u32 {
        while self.0[x as usize] != x {
            let p = self.0[x as usize];
            self.0[x as usize] = self.0[p as usize];
            x = p;
        }
        x
    }
    fn union(&mut self, a: u32, b: u32) {
        let (a, b) = (self.find(a), self.find(b));
        if a != b {
            self.0[a.max(b) as usize] = a.min(b);
        }
    }
}

/// Checks `tiling` of `mesh` from the outputs alone, condition (5) at the
/// cut ratio the tiling was made with (`tiling.options.cut_ratio`).
pub fn verify(mesh: &TriMesh, tiling: &Tiling) -> Report {
    verify_at_cut_ratio(mesh, tiling, tiling.options.cut_ratio)
}

/// [`verify`], with condition (5) checked at `cut_ratio` (0: not checked).
/// At the tiling's own cut ratio the failures found must be those the tiling
/// reports (`stats.cut_ratio_violations`: the repairs could not remove them);
/// at another ratio every failure found is a failure of the check.
pub fn verify_at_cut_ratio(mesh: &TriMesh, tiling: &Tiling, cut_ratio: f64) -> Report {
    let mut r = Report {
        tiles: tiling.tile_count(),
        ..Default::default()
    };
    let conn_in = match validate(mesh) {
        Ok(c) => c,
        Err(e) => {
            r.fail(format!("the input is not valid: {e}"));
            return r;
        }
    };
    let nv = mesh.positions.len();
    let nf = mesh.triangles.len();
    let nt = tiling.tile_count();
    let face_based = tiling.method == Method::FaceBased;
    // The seeds and triple points are of the method's kind.
    let kinds_match = match (&tiling.seeds, &tiling.triple_points) {
        (Seeds::Vertices(_), TriplePoints::InFaces(_)) => !face_based,
        (Seeds::Faces(_), TriplePoints::AtVertices(_)) => face_based,
        _ => false,
    };
    if !kinds_match || tiling.options.method != tiling.method {
        r.fail(format!(
            "a {:?} tiling with {} seeds and {} triple points (options: {:?})",
            tiling.method,
            if matches!(tiling.seeds, Seeds::Vertices(_)) {
                "vertex"
            } else {
                "face"
            },
            if matches!(tiling.triple_points, TriplePoints::InFaces(_)) {
                "in-face"
            } else {
                "at-vertex"
            },
            tiling.options.method
        ));
        return r;
    }
    // Outputs agree in size and with each other.
    if tiling.vertex_tile.len() != nv || tiling.face_tile.len() != nf {
        r.fail(format!(
            "{} vertex tiles for {nv} vertices, {} face tiles for {nf} faces",
            tiling.vertex_tile.len(),
            tiling.face_tile.len()
        ));
        return r;
    }
    if face_based {
        // Tiles are sets of faces: the retriangulated mesh is the input itself.
        if tiling.vertex_tile.iter().any(|t| t.is_valid()) {
            r.fail("a face-based tiling gives vertices a tile".into());
        }
        if tiling.retriangulated != *mesh || tiling.retriangulated_face_tile != tiling.face_tile {
            r.fail(
                "a face-based tiling's retriangulated mesh is not the input with its face tiles"
                    .into(),
            );
        }
        if tiling.seeds.faces().len() != nt {
            r.fail(format!(
                "{} seed faces for {nt} tiles",
                tiling.seeds.faces().len()
            ));
            return r;
        }
        for (t, &s) in tiling.seeds.faces().iter().enumerate() {
            if s.idx() >= nf || tiling.face_tile[s.idx()] != TileId::from(t) {
                r.fail(format!("seed face {s} of tile {t} is not in tile {t}"));
            }
        }
    } else {
        for v in 0..nv {
            let t = tiling.vertex_tile[v];
            let unref = conn_in.is_unreferenced(VertexId::from(v));
            if unref == t.is_valid() || (t.is_valid() && t.idx() >= nt) {
                r.fail(format!(
                    "vertex {v} has tile {t:?} (unreferenced: {unref}, tiles: {nt})"
                ));
            }
        }
        if tiling.seeds.vertices().len() != nt {
            r.fail(format!(
                "{} seeds for {nt} tiles",
                tiling.seeds.vertices().len()
            ));
            return r;
        }
        for (t, &s) in tiling.seeds.vertices().iter().enumerate() {
            if s.idx() >= nv || tiling.vertex_tile[s.idx()] != TileId::from(t) {
                r.fail(format!("seed {s} of tile {t} is not in tile {t}"));
            }
        }
        if !r.is_ok() {
            return r;
        }
        for (f, tri) in mesh.triangles.iter().enumerate() {
            let l = tri.map(|v| tiling.vertex_tile[v as usize]);
            let whole = if l[0] == l[1] && l[1] == l[2] {
                l[0]
            } else {
                TileId::INVALID
            };
            if tiling.face_tile[f] != whole {
                r.fail(format!(
                    "face {f} has tile {:?}, its corners {l:?}",
                    tiling.face_tile[f]
                ));
            }
        }
    }
    if !r.is_ok() {
        return r;
    }

    let retri = &tiling.retriangulated;
    if retri.positions.len() < nv || retri.positions[..nv] != mesh.positions[..] {
        r.fail("the retriangulated mesh does not start with the input vertices, unmoved".into());
        return r;
    }
    if tiling.retriangulated_face_tile.len() != retri.triangles.len()
        || tiling
            .retriangulated_face_tile
            .iter()
            .any(|t| t.idx() >= nt)
    {
        r.fail("retriangulated face tiles are missing or out of range".into());
        return r;
    }
    // The input's invariants, then its connectivity is let go: the
    // retriangulated mesh's is built next (the peak memory of the check).
    let mut topo_in = topology::components(&conn_in);
    drop(conn_in);
    let conn_r = match validate(retri) {
        Ok(c) => c,
        Err(e) => {
            r.fail(format!("the retriangulated mesh is not valid: {e}"));
            return r;
        }
    };
    if !face_based {
        check_subdivision(&mut r, mesh, tiling);
    }
    let ftile = &tiling.retriangulated_face_tile;
    for (f, t) in retri.triangles.iter().enumerate() {
        for &v in t {
            if !face_based && (v as usize) < nv && tiling.vertex_tile[v as usize] != ftile[f] {
                r.fail(format!(
                    "retriangulated triangle {f} is in tile {} but its corner {v} is in tile {}",
                    ftile[f], tiling.vertex_tile[v as usize]
                ));
            }
        }
    }
    let mut topo_r = topology::components(&conn_r);
    topo_in.sort_unstable();
    topo_r.sort_unstable();
    if topo_in != topo_r {
        r.fail(format!(
            "the retriangulated mesh's topology {topo_r:?} differs from the input's {topo_in:?}"
        ));
    }
    check_tiles(&mut r, retri, &conn_r, ftile, tiling, nt, cut_ratio);
    check_base(&mut r, mesh, tiling, &topo_in);
    r
}

fn edge_len(m: &TriMesh, a: VertexId, b: VertexId) -> f64 {
    (m.positions[a.idx()] - m.positions[b.idx()]).length()
}

/// Disks, meeting points, cuts, boundary arcs and condition (5), in the
/// retriangulated mesh.
fn check_tiles(
    r: &mut Report,
    m: &TriMesh,
    conn: &Connectivity,
    ftile: &[TileId],
    tiling: &Tiling,
    nt: usize,
    cut_ratio: f64,
) {
    let nv = conn.vertex_count();
    // Per vertex: the tiles around it and whether each forms one fan.
    let mut inc_offset = vec![0u32; nv + 1];
    let mut inc_tile: Vec<TileId> = Vec::new();
    let mut vcount = vec![0i64; nt];
    let mut local: Vec<(TileId, u32)> = Vec::new();
    let mut valid: Vec<TileId> = Vec::new();
    for v in 0..nv {
        let vid = VertexId::from(v);
        inc_offset[v] = inc_tile.len() as u32;
        local.clear();
        valid.clear();
        valid.extend(
            conn.ring_faces(vid)
                .iter()
                .filter(|f| f.is_valid())
                .map(|f| ftile[f.idx()]),
        );
        let n = valid.len();
        let open = conn.is_boundary_vertex(vid);
        for i in 0..n {
            let starts = if open {
                i == 0 || valid[i - 1] != valid[i]
            } else {
                valid[(i + n - 1) % n] != valid[i]
            };
            match local.iter_mut().find(|(t, _)| *t == valid[i]) {
                Some(e) => e.1 += starts as u32,
                None => local.push((valid[i], starts as u32)),
            }
        }
        if !open && local.len() == 1 {
            local[0].1 = 1; // the whole ring in one tile
        }
        for &(t, runs) in &local {
            if runs > 1 {
                r.fail(format!(
                    "tile {t} is pinched at retriangulated vertex {v} ({runs} fans)"
                ));
            }
            vcount[t.idx()] += 1;
            inc_tile.push(t);
        }
        let limit = if open { 2 } else { 3 };
        if local.len() > limit {
            r.fail(format!(
                "{} tiles meet at retriangulated vertex {v} ({} vertex; at most {limit} allowed)",
                local.len(),
                if open { "a boundary" } else { "an interior" }
            ));
        }
    }
    inc_offset[nv] = inc_tile.len() as u32;
    let inc = |v: VertexId, t: TileId| -> u32 {
        let (lo, hi) = (
            inc_offset[v.idx()] as usize,
            inc_offset[v.idx() + 1] as usize,
        );
        (lo..hi)
            .find(|&i| inc_tile[i] == t)
            .map(|i| i as u32)
            .unwrap_or(u32::MAX)
    };

    // Edges: per tile counts; tile borders; connectivity of each tile's faces.
    let mut ecount = vec![0i64; nt];
    let mut fcount = vec![0i64; nt];
    for t in ftile {
        fcount[t.idx()] += 1;
    }
    let mut face_uf = UnionFind::new(conn.face_count());
    let mut loop_uf = UnionFind::new(inc_tile.len());
    let mut on_tile_border = vec![false; inc_tile.len()];
    let mut perimeter = vec![0.0f64; nt];
    // Border edges between two tiles, and mesh-boundary edges per tile.
    let mut cut_edges: Vec<([TileId; 2], VertexId, VertexId, f64, u32)> = Vec::new();
    let mut bnd_edges: Vec<(TileId, VertexId, VertexId)> = Vec::new();
    for e in 0..conn.edge_count() {
        let e = crate::ids::EdgeId::from(e);
        let [a, b] = conn.edge(e);
        let [f1, f2] = conn.edge_faces(e);
        let len = edge_len(m, a, b);
        let mut border = |t: TileId, r: &mut Report| {
            ecount[t.idx()] += 1;
            let (ia, ib) = (inc(a, t), inc(b, t));
            if ia == u32::MAX || ib == u32::MAX {
                r.fail(format!(
                    "edge ({a}, {b}) of tile {t} has a corner outside it"
                ));
                return;
            }
            on_tile_border[ia as usize] = true;
            on_tile_border[ib as usize] = true;
            loop_uf.union(ia, ib);
            perimeter[t.idx()] += len;
        };
        if !f2.is_valid() {
            let t = ftile[f1.idx()];
            border(t, r);
            bnd_edges.push((t, a, b));
        } else if ftile[f1.idx()] == ftile[f2.idx()] {
            ecount[ftile[f1.idx()].idx()] += 1;
            face_uf.union(f1.0, f2.0);
        } else {
            let (t1, t2) = (ftile[f1.idx()], ftile[f2.idx()]);
            border(t1, r);
            border(t2, r);
            cut_edges.push(([t1.min(t2), t1.max(t2)], a, b, len, e.0));
        }
    }
    // Connected, Euler characteristic 1, one boundary loop. Both union-finds
    // join elements of one tile only, so a tile's pieces (loops) are its
    // faces (border corners) that are their own root.
    let mut pieces = vec![0u32; nt];
    for f in 0..conn.face_count() {
        if face_uf.find(f as u32) == f as u32 {
            pieces[ftile[f].idx()] += 1;
        }
    }
    let mut loops = vec![0u32; nt];
    for (i, &t) in inc_tile.iter().enumerate() {
        if on_tile_border[i] && loop_uf.find(i as u32) == i as u32 {
            loops[t.idx()] += 1;
        }
    }
    for t in 0..nt {
        let chi = vcount[t] - ecount[t] + fcount[t];
        if fcount[t] == 0 {
            r.fail(format!(
                "tile {t} has no triangle in the retriangulated mesh"
            ));
        } else if pieces[t] != 1 || chi != 1 || loops[t] != 1 {
            r.fail(format!(
                "tile {t} is not a disk: {} pieces, Euler characteristic {chi}, {} boundary loops",
                pieces[t], loops[t]
            ));
        }
    }

    // Cuts: per pair, connected pieces of its border edges; each an arc.
    cut_edges.sort_unstable_by_key(|x| (x.0, x.4));
    // Cut of each edge (u32::MAX: none), and per vertex its index within the
    // current group (scratch, reset after each group).
    let mut cut_of_edge = vec![u32::MAX; conn.edge_count()];
    let mut local_id = vec![u32::MAX; nv];
    let mut cut_len: Vec<f64> = Vec::new();
    let mut cut_tiles: Vec<[TileId; 2]> = Vec::new();
    let mut group_vertices: Vec<u32> = Vec::new();
    let mut deg: Vec<u32> = Vec::new();
    let mut ends: Vec<(u32, u32)> = Vec::new();
    let mut uf = UnionFind::new(0);
    let mut roots: Vec<u32> = Vec::new();
    let mut per_vertex_root: Vec<u32> = Vec::new();
    let mut d: Vec<u32> = Vec::new();
    for group in cut_edges.chunk_by(|x, y| x.0 == y.0) {
        let pair = group[0].0;
        group_vertices.clear();
        deg.clear();
        ends.clear();
        let mut id = |v: VertexId, deg: &mut Vec<u32>| -> u32 {
            if local_id[v.idx()] == u32::MAX {
                local_id[v.idx()] = group_vertices.len() as u32;
                group_vertices.push(v.0);
                deg.push(0);
            }
            local_id[v.idx()]
        };
        for &(_, a, b, _, _) in group {
            let (ia, ib) = (id(a, &mut deg), id(b, &mut deg));
            deg[ia as usize] += 1;
            deg[ib as usize] += 1;
            ends.push((ia, ib));
        }
        uf.0.clear();
        uf.0.extend(0..deg.len() as u32);
        for &(ia, ib) in &ends {
            uf.union(ia, ib);
        }
        per_vertex_root.clear();
        per_vertex_root.extend((0..deg.len() as u32).map(|i| uf.find(i)));
        roots.clear();
        roots.extend_from_slice(&per_vertex_root);
        roots.sort_unstable();
        roots.dedup();
        if roots.len() > 1 {
            r.fail(format!(
                "tiles {} and {} share {} cuts",
                pair[0],
                pair[1],
                roots.len()
            ));
        }
        let first_cut = cut_len.len();
        for root in &roots {
            d.clear();
            d.extend(
                (0..deg.len())
                    .filter(|&i| per_vertex_root[i] == *root)
                    .map(|i| deg[i]),
            );
            let ones = d.iter().filter(|&&x| x == 1).count();
            if d.iter().any(|&x| x > 2) || ones != 2 {
                r.fail(format!(
                    "a cut between tiles {} and {} is not an arc with two ends ({} ends{})",
                    pair[0],
                    pair[1],
                    ones,
                    if ones == 0 {
                        ": it closes into a loop"
                    } else {
                        ""
                    }
                ));
            }
            cut_len.push(0.0);
            cut_tiles.push(pair);
        }
        for &(_, a, _, len, e) in group {
            let root = per_vertex_root[local_id[a.idx()] as usize];
            let k = first_cut + roots.binary_search(&root).unwrap_or(0);
            cut_len[k] += len;
            cut_of_edge[e as usize] = k as u32;
        }
        for &v in &group_vertices {
            local_id[v as usize] = u32::MAX;
        }
    }
    r.cuts = cut_len.len();

    // Boundary: one arc per tile, holding its seed.
    bnd_edges.sort_unstable_by_key(|x| x.0);
    // Per vertex, its count of boundary edges in the current group (scratch).
    let mut bdeg = vec![0u32; nv];
    for group in bnd_edges.chunk_by(|x, y| x.0 == y.0) {
        let t = group[0].0;
        for &(_, a, b) in group {
            bdeg[a.idx()] += 1;
            bdeg[b.idx()] += 1;
        }
        let mut ones = 0usize;
        for &(_, a, b) in group {
            ones += (bdeg[a.idx()] == 1) as usize + (bdeg[b.idx()] == 1) as usize;
        }
        let arcs = ones / 2 + usize::from(ones == 0);
        if ones != 2 {
            r.fail(format!(
                "tile {t} meets the mesh boundary along {arcs} {}",
                if ones == 0 { "closed loop(s)" } else { "arcs" }
            ));
        }
        // The seed (a vertex, or a face for the face-based method) on the arc.
        let on_arc = match tiling.method {
            Method::VertexBased => bdeg[tiling.seeds.vertices()[t.idx()].idx()] > 0,
            Method::FaceBased => {
                let f = tiling.seeds.faces()[t.idx()];
                let tri = m.triangles[f.idx()];
                tri.iter().any(|&v| bdeg[v as usize] > 0)
            }
        };
        if !on_arc {
            r.fail(format!(
                "tile {t} meets the mesh boundary but its seed is not on it"
            ));
        }
        for &(_, a, b) in group {
            bdeg[a.idx()] = 0;
            bdeg[b.idx()] = 0;
        }
    }

    // Condition (5): at every triple point, each tile's two cuts there.
    if cut_ratio > 0.0 {
        let ring_tiles =
            |v: VertexId| &inc_tile[inc_offset[v.idx()] as usize..inc_offset[v.idx() + 1] as usize];
        let mut cuts: Vec<usize> = Vec::new();
        let mut mine: Vec<usize> = Vec::new();
        for v in 0..nv {
            let vid = VertexId::from(v);
            if ring_tiles(vid).len() != 3 || conn.is_boundary_vertex(vid) {
                continue;
            }
            cuts.clear();
            cuts.extend(
                conn.ring_edges(vid)
                    .iter()
                    .map(|e| cut_of_edge[e.idx()])
                    .filter(|&c| c != u32::MAX)
                    .map(|c| c as usize),
            );
            for &t in ring_tiles(vid) {
                mine.clear();
                mine.extend(cuts.iter().copied().filter(|&c| cut_tiles[c].contains(&t)));
                if mine.len() != 2 || perimeter[t.idx()] <= 0.0 {
                    continue;
                }
                let ratio = (cut_len[mine[0]] + cut_len[mine[1]]) / perimeter[t.idx()];
                if ratio <= cut_ratio * (1.0 - 1e-9) {
                    r.cut_ratio_violations += 1;
                } else if ratio <= cut_ratio * (1.0 + 1e-9) {
                    r.cut_ratio_borderline += 1;
                }
            }
        }
        let reported = tiling.stats.cut_ratio_violations as usize;
        if cut_ratio != tiling.options.cut_ratio {
            if r.cut_ratio_violations > 0 {
                r.fail(format!(
                    "{} condition (5) failures at cut_ratio {cut_ratio} (the tiling was made with cut_ratio {})",
                    r.cut_ratio_violations, tiling.options.cut_ratio
                ));
            }
        } else if reported < r.cut_ratio_violations
            || reported > r.cut_ratio_violations + r.cut_ratio_borderline
        {
            r.fail(format!(
                "{} condition (5) failures found, {} reported",
                r.cut_ratio_violations, reported
            ));
        }
    }
}

/// The base mesh: a manifold simplicial surface like the input.
fn check_base(
    r: &mut Report,
    mesh: &TriMesh,
    tiling: &Tiling,
    topo_in: &[topology::ComponentTopology],
) {
    let base = &tiling.base;
    let nt = tiling.tile_count();
    if base.positions.len() != nt {
        r.fail(format!(
            "the base mesh has {} vertices for {} tiles",
            base.positions.len(),
            nt
        ));
        return;
    }
    if tiling.method == Method::FaceBased {
        check_face_based_base(r, mesh, tiling);
    } else {
        for (t, &s) in tiling.seeds.vertices().iter().enumerate() {
            if base.positions[t] != mesh.positions[s.idx()] {
                r.fail(format!("base vertex {t} is not at its seed {s}"));
            }
        }
    }
    if tiling.method == Method::VertexBased
        && tiling.triple_points.in_faces().len() != base.triangles.len()
    {
        r.fail("the base mesh's face sources are missing".into());
        return;
    }
    for (i, (bt, f)) in base
        .triangles
        .iter()
        .zip(tiling.triple_points.in_faces())
        .enumerate()
    {
        let t = mesh
            .triangles
            .get(f.idx())
            .copied()
            .unwrap_or([u32::MAX; 3]);
        let tiles = t.map(|v| tiling.vertex_tile.get(v as usize).map_or(u32::MAX, |t| t.0));
        if &tiles != bt {
            r.fail(format!(
                "base triangle {i} is not the triple point of input triangle {f}"
            ));
        }
    }
    let conn_b = match validate(base) {
        Ok(c) => c,
        Err(e) => {
            r.fail(format!(
                "the base mesh is not a manifold simplicial surface: {e}"
            ));
            return;
        }
    };
    if let Some(t) = (0..nt).find(|&t| conn_b.is_unreferenced(VertexId::from(t))) {
        r.fail(format!("base vertex {t} is in no base triangle"));
    }
    let mut topo_b = topology::components(&conn_b);
    topo_b.sort_unstable();
    if topo_b != topo_in {
        r.fail(format!(
            "the base mesh's topology {topo_b:?} differs from the input's {topo_in:?}"
        ));
    }
}

/// A face-based base mesh: vertices at the centroids of the seed faces, a
/// triangle for every vertex where three tiles meet, on those three tiles.
fn check_face_based_base(r: &mut Report, mesh: &TriMesh, tiling: &Tiling) {
    let centroid = |f: crate::ids::FaceId| {
        let t = mesh.triangles[f.idx()];
        (mesh.positions[t[0] as usize]
            + mesh.positions[t[1] as usize]
            + mesh.positions[t[2] as usize])
            / 3.0
    };
    for (t, &s) in tiling.seeds.faces().iter().enumerate() {
        if tiling.base.positions[t] != centroid(s) {
            r.fail(format!(
                "base vertex {t} is not at the centroid of its seed face {s}"
            ));
        }
    }
    if tiling.triple_points.at_vertices().len() != tiling.base.triangles.len() {
        r.fail("the base mesh's vertex sources are missing".into());
        return;
    }
    let mut around: Vec<Vec<u32>> = vec![Vec::new(); mesh.positions.len()];
    for (f, t) in mesh.triangles.iter().enumerate() {
        for &v in t {
            around[v as usize].push(tiling.face_tile[f].0);
        }
    }
    for (i, (bt, v)) in tiling
        .base
        .triangles
        .iter()
        .zip(tiling.triple_points.at_vertices())
        .enumerate()
    {
        let Some(a) = around.get_mut(v.idx()) else {
            r.fail(format!(
                "base triangle {i} comes from vertex {v}, which does not exist"
            ));
            continue;
        };
        a.sort_unstable();
        a.dedup();
        let mut want = bt.to_vec();
        want.sort_unstable();
        if *a != want {
            r.fail(format!(
                "base triangle {i} is not the triple point at vertex {v}"
            ));
        }
    }
}

/// The retriangulated mesh is exactly a subdivision of the input, orientation
/// kept: every new vertex sits where its source (an input edge's midpoint or
/// an input face's centroid) says; every triangle lies in its source face,
/// with corners among that face's corners, edge midpoints and centroid; and
/// in barycentric coordinates of the source face (exact integers, sixths) the
/// triangles of a face have positive area summing to the face's: they cover
/// it once, without overlap, oriented like it.
fn check_subdivision(r: &mut Report, mesh: &TriMesh, tiling: &Tiling) {
    use crate::tiling::NewVertex;
    let nv = mesh.positions.len();
    let nf = mesh.triangles.len();
    let retri = &tiling.retriangulated;
    if retri.positions.len() != nv + tiling.new_vertex_source.len()
        || tiling.retriangulated_face_source.len() != retri.triangles.len()
    {
        r.fail("the retriangulated mesh's vertex or face sources are missing".into());
        return;
    }
    let pos = &mesh.positions;
    for (i, src) in tiling.new_vertex_source.iter().enumerate() {
        let want = match *src {
            NewVertex::EdgeMidpoint(a, b) if a.idx() < nv && b.idx() < nv => {
                (pos[a.idx()] + pos[b.idx()]) * 0.5
            }
            NewVertex::FaceCentroid(f) if f.idx() < nf => {
                let t = mesh.triangles[f.idx()];
                (pos[t[0] as usize] + pos[t[1] as usize] + pos[t[2] as usize]) / 3.0
            }
            _ => {
                r.fail(format!(
                    "new vertex {} has a source outside the input",
                    nv + i
                ));
                continue;
            }
        };
        let got = retri.positions[nv + i];
        if (got - want).length() > 1e-12 * (1.0 + want.length()) {
            r.fail(format!(
                "new vertex {} is not at its source {src:?}",
                nv + i
            ));
        }
    }
    // Barycentric coordinates (in sixths) of a retriangulated vertex in face f.
    let bary = |f: usize, v: u32| -> Option<[i64; 3]> {
        let t = mesh.triangles[f];
        let corner = |x: u32| t.iter().position(|&c| c == x);
        if (v as usize) < nv {
            let k = corner(v)?;
            let mut b = [0; 3];
            b[k] = 6;
            return Some(b);
        }
        match tiling.new_vertex_source[v as usize - nv] {
            NewVertex::EdgeMidpoint(a, c) => {
                let (i, j) = (corner(a.0)?, corner(c.0)?);
                let mut b = [0; 3];
                b[i] = 3;
                b[j] = 3;
                Some(b)
            }
            NewVertex::FaceCentroid(g) if g.idx() == f => Some([2, 2, 2]),
            NewVertex::FaceCentroid(_) => None,
        }
    };
    let mut area = vec![0i64; nf];
    for (k, (tri, src)) in retri
        .triangles
        .iter()
        .zip(&tiling.retriangulated_face_source)
        .enumerate()
    {
        let f = src.idx();
        if f >= nf {
            r.fail(format!("retriangulated triangle {k} has no source face"));
            continue;
        }
        let (Some(b0), Some(b1), Some(b2)) = (bary(f, tri[0]), bary(f, tri[1]), bary(f, tri[2]))
        else {
            r.fail(format!(
                "retriangulated triangle {k} has a corner outside its source face {f}"
            ));
            continue;
        };
        let b = [b0, b1, b2];
        // Twice the signed area in the (b0, b1) plane.
        let a2 =
            (b[1][0] - b[0][0]) * (b[2][1] - b[0][1]) - (b[2][0] - b[0][0]) * (b[1][1] - b[0][1]);
        if a2 <= 0 {
            r.fail(format!(
                "retriangulated triangle {k} is flipped or flat in its source face {f}"
            ));
        }
        area[f] += a2;
    }
    if let Some(f) = (0..nf).find(|&f| area[f] != 36) {
        r.fail(format!(
            "the retriangulated triangles of input face {f} do not cover it exactly once"
        ));
    }
}
