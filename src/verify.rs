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

use crate::connectivity::{AroundVertices, Connectivity};
use crate::ids::{CutId, EdgeId, FaceId, TileId, VertexId};
use crate::mesh::{midpoint, TriMesh};
use crate::retriangulate::NewVertex;
use crate::tiling::{Method, Seeds, Tiling, TriplePoints};
use crate::topology::{self, ComponentTopology, Summary};
use crate::validate::{validate, validate_beside};
use vtile_prefetch::prefetch;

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
    /// The input's invariants, as the verifier found them (`None` when the
    /// input is not a valid mesh): what the command line reports, without
    /// building the input's connectivity a third time.
    pub input: Option<Summary>,
    /// Milliseconds the checks took.
    pub ms: f64,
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

/// A check found the outputs too broken for the checks that rely on them.
struct Stop;

/// What a check that may stop the verification returns.
type Checked<T = ()> = Result<T, Stop>;

/// Stops when any check so far has failed.
fn stop_on_failure(r: &Report) -> Checked {
    if r.is_ok() {
        Ok(())
    } else {
        Err(Stop)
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
    checked_report(tiling, |r| {
        let conn_in = validated(r, mesh, "the input is not valid")?;
        check_all(r, mesh, conn_in, None, tiling, cut_ratio)
    })
}

/// Tiles `mesh` ([`crate::tile_with_progress`]) and checks the tiling
/// ([`verify`]): what every command-line run does. The input's connectivity
/// is built once for both: it depends on the input alone, and building it
/// again would build the very same (the verifier's own checks all run).
/// The input's topology, which the verifier computes from that
/// connectivity, is computed beside the tiling (mostly one thread's work)
/// where that pays.
pub fn tile_verified(
    mesh: &TriMesh,
    options: &crate::Options,
    progress: &mut dyn FnMut(f32, &str),
) -> Result<(Tiling, Report), crate::Error> {
    let (conn_in, stats) = crate::tiling::validated(mesh, options, progress)?;
    let (tiling, topo_in) =
        crate::tiling::tile_beside(mesh, &conn_in, options, stats, progress, || {
            topology::components(&conn_in)
        });
    let tiling = tiling?;
    progress(0.97, "verifying");
    let report = checked_report(&tiling, |r| {
        check_all(
            r,
            mesh,
            conn_in,
            Some(topo_in),
            &tiling,
            tiling.options.cut_ratio,
        )
    });
    progress(1.0, "done");
    Ok((tiling, report))
}

/// The report of `checks` on `tiling`, timed.
fn checked_report(tiling: &Tiling, checks: impl FnOnce(&mut Report) -> Checked) -> Report {
    let t = std::time::Instant::now();
    let mut r = Report {
        tiles: tiling.tile_count(),
        ..Default::default()
    };
    // A stop is already a failure in the report.
    let _ = checks(&mut r);
    r.ms = t.elapsed().as_secs_f64() * 1e3;
    r
}

/// Every check, in order: each relies on what the ones before it
/// established. `conn_in`: the input's connectivity (let go half-way);
/// `topo_in`: its topology, if already computed from it.
fn check_all(
    r: &mut Report,
    mesh: &TriMesh,
    conn_in: Connectivity,
    topo_in: Option<Vec<ComponentTopology>>,
    tiling: &Tiling,
    cut_ratio: f64,
) -> Checked {
    let labels = |r: &mut Report| -> Checked {
        check_method_kinds(r, tiling)?;
        check_label_sizes(r, mesh, tiling)?;
        match tiling.method {
            Method::FaceBased => check_face_labels(r, mesh, tiling)?,
            Method::VertexBased => check_vertex_labels(r, mesh, &conn_in, tiling)?,
        }
        stop_on_failure(r)?;
        check_retriangulated_outputs(r, mesh, tiling)
    };
    // Each topology (a union-find over the faces) beside checks that do not
    // need it, where that pays; the failures come in the same order.
    let split = crate::parallel::parts(mesh.triangles.len()) > 1;
    let (mut topo_in, checked) = match topo_in {
        Some(topo) => (topo, labels(r)),
        None => crate::parallel::join(split, || topology::components(&conn_in), || labels(r)),
    };
    r.input = Some(topology::summary_of(&conn_in, &topo_in));
    checked?;
    // The input's connectivity is let go: the retriangulated mesh's is
    // built next (the peak memory of the check).
    drop(conn_in);
    // The subdivision, which reads the sources alone, beside the
    // retriangulated mesh's connectivity, into a report of its own that comes
    // first after it; the tiles around each vertex as soon as the faces
    // around it are known, beside the edge numbering (which runs on one
    // thread), first in the tiles' report. The failures in the same order
    // either way, none of these when the mesh is not valid.
    let retri = &tiling.retriangulated;
    let face_tile = &tiling.retriangulated_face_tile;
    let mut of_subdivision = Report::default();
    let (conn_r, ()) = crate::parallel::join(
        split,
        || {
            validate_beside(retri, |rings| {
                let mut of_tiles = Report::default();
                let around =
                    check_vertex_tiles(&mut of_tiles, rings, face_tile, tiling.tile_count());
                (of_tiles, around)
            })
            .map_err(|e| {
                r.fail(format!("the retriangulated mesh is not valid: {e}"));
                Stop
            })
        },
        || {
            if tiling.method == Method::VertexBased {
                check_subdivision(&mut of_subdivision, mesh, tiling);
                check_corner_tiles(&mut of_subdivision, mesh.positions.len(), tiling);
            }
        },
    );
    let (conn_r, (mut of_tiles, around)) = conn_r?;
    for f in of_subdivision.failures {
        r.fail(f);
    }
    let tiled = TiledMesh {
        mesh: retri,
        conn: &conn_r,
        face_tile,
        tiles: tiling.tile_count(),
    };
    // The tiles (the longest check) beside the retriangulated mesh's
    // topology, into a report of their own that is appended after: the
    // failures in the same order either way.
    let (topo_r, ()) = crate::parallel::join(
        split,
        || topology::components(&conn_r),
        || check_tiles(&mut of_tiles, &tiled, &around, tiling, cut_ratio),
    );
    topo_in.sort_unstable();
    check_topology(r, "the retriangulated mesh's", topo_r, &topo_in);
    for f in of_tiles.failures {
        r.fail(f);
    }
    r.cuts = of_tiles.cuts;
    r.cut_ratio_violations = of_tiles.cut_ratio_violations;
    r.cut_ratio_borderline = of_tiles.cut_ratio_borderline;
    check_base(r, mesh, tiling, &topo_in)
}

/// The connectivity of `mesh`, or a failure "`what`: why".
fn validated(r: &mut Report, mesh: &TriMesh, what: &str) -> Checked<Connectivity> {
    validate(mesh).map_err(|e| {
        r.fail(format!("{what}: {e}"));
        Stop
    })
}

/// `got` (any order) are the invariants `want` (sorted) of the input.
fn check_topology(
    r: &mut Report,
    whose: &str,
    mut got: Vec<ComponentTopology>,
    want: &[ComponentTopology],
) {
    got.sort_unstable();
    if got != want {
        r.fail(format!(
            "{whose} topology {got:?} differs from the input's {want:?}"
        ));
    }
}

/// The seeds and triple points are of the method's kind, and the method is
/// the options'.
fn check_method_kinds(r: &mut Report, tiling: &Tiling) -> Checked {
    let face_based = tiling.method == Method::FaceBased;
    let kinds_match = match (&tiling.seeds, &tiling.triple_points) {
        (Seeds::Vertices(_), TriplePoints::InFaces(_)) => !face_based,
        (Seeds::Faces(_), TriplePoints::AtVertices(_)) => face_based,
        _ => false,
    };
    if kinds_match && tiling.options.method == tiling.method {
        return Ok(());
    }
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
    Err(Stop)
}

/// One tile per input vertex and per input face.
fn check_label_sizes(r: &mut Report, mesh: &TriMesh, tiling: &Tiling) -> Checked {
    let (nv, nf) = (mesh.positions.len(), mesh.triangles.len());
    if tiling.vertex_tile.len() == nv && tiling.face_tile.len() == nf {
        return Ok(());
    }
    r.fail(format!(
        "{} vertex tiles for {nv} vertices, {} face tiles for {nf} faces",
        tiling.vertex_tile.len(),
        tiling.face_tile.len()
    ));
    Err(Stop)
}

/// Face-based: tiles are sets of faces, the retriangulated mesh is the input
/// itself, and every seed face is in its tile.
fn check_face_labels(r: &mut Report, mesh: &TriMesh, tiling: &Tiling) -> Checked {
    if tiling.vertex_tile.iter().any(|t| t.is_valid()) {
        r.fail("a face-based tiling gives vertices a tile".into());
    }
    if tiling.retriangulated != *mesh || tiling.retriangulated_face_tile != tiling.face_tile {
        r.fail(
            "a face-based tiling's retriangulated mesh is not the input with its face tiles".into(),
        );
    }
    check_seeds(r, tiling, &tiling.face_tile, ["seed face", "seed faces"])
}

/// One seed per tile, each in its tile; `tile_of` is the tile of each element
/// a seed can be (vertex or face), `[one, many]` how the messages name seeds.
/// The seeds are of the method's kind (checked before).
fn check_seeds(
    r: &mut Report,
    tiling: &Tiling,
    tile_of: &[TileId],
    [one, many]: [&str; 2],
) -> Checked {
    let nt = tiling.tile_count();
    if tiling.seeds.len() != nt {
        r.fail(format!("{} {many} for {nt} tiles", tiling.seeds.len()));
        return Err(Stop);
    }
    for (t, s) in tiling.seeds.indices().enumerate() {
        if s as usize >= tile_of.len() || tile_of[s as usize] != TileId::from(t) {
            r.fail(format!("{one} {s} of tile {t} is not in tile {t}"));
        }
    }
    Ok(())
}

/// Vertex-based: every referenced vertex has a tile, every seed is in its
/// tile, and a face is in a tile exactly when its three corners are.
fn check_vertex_labels(
    r: &mut Report,
    mesh: &TriMesh,
    conn_in: &Connectivity,
    tiling: &Tiling,
) -> Checked {
    let (nv, nt) = (mesh.positions.len(), tiling.tile_count());
    for v in 0..nv {
        let t = tiling.vertex_tile[v];
        let unref = conn_in.is_unreferenced(VertexId::from(v));
        if unref == t.is_valid() || (t.is_valid() && t.idx() >= nt) {
            r.fail(format!(
                "vertex {v} has tile {t:?} (unreferenced: {unref}, tiles: {nt})"
            ));
        }
    }
    check_seeds(r, tiling, &tiling.vertex_tile, ["seed", "seeds"])?;
    stop_on_failure(r)?;
    check_face_tiles(r, mesh, tiling);
    Ok(())
}

/// A face is in the tile of its corners when they agree, in none otherwise.
fn check_face_tiles(r: &mut Report, mesh: &TriMesh, tiling: &Tiling) {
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

/// The retriangulated mesh starts with the input vertices, unmoved, and each
/// of its triangles has a tile.
fn check_retriangulated_outputs(r: &mut Report, mesh: &TriMesh, tiling: &Tiling) -> Checked {
    let nv = mesh.positions.len();
    let retri = &tiling.retriangulated;
    if retri.positions.len() < nv || retri.positions[..nv] != mesh.positions[..] {
        r.fail("the retriangulated mesh does not start with the input vertices, unmoved".into());
        return Err(Stop);
    }
    let nt = tiling.tile_count();
    let ftile = &tiling.retriangulated_face_tile;
    if ftile.len() != retri.triangles.len() || ftile.iter().any(|t| t.idx() >= nt) {
        r.fail("retriangulated face tiles are missing or out of range".into());
        return Err(Stop);
    }
    Ok(())
}

/// Every retriangulated triangle is in the tile of its input-vertex corners.
fn check_corner_tiles(r: &mut Report, nv: usize, tiling: &Tiling) {
    let ftile = &tiling.retriangulated_face_tile;
    for (f, t) in tiling.retriangulated.triangles.iter().enumerate() {
        for &v in t {
            if (v as usize) < nv && tiling.vertex_tile[v as usize] != ftile[f] {
                r.fail(format!(
                    "retriangulated triangle {f} is in tile {} but its corner {v} is in tile {}",
                    ftile[f], tiling.vertex_tile[v as usize]
                ));
            }
        }
    }
}

/// The retriangulated mesh, its connectivity and its face tiles (each below
/// `tiles`): what the checks of the tiles read.
struct TiledMesh<'a> {
    mesh: &'a TriMesh,
    conn: &'a Connectivity,
    face_tile: &'a [TileId],
    tiles: usize,
}

fn edge_len(m: &TriMesh, a: VertexId, b: VertexId) -> f64 {
    (m.positions[a.idx()] - m.positions[b.idx()]).length()
}

/// Disks, cuts, boundary arcs and condition (5), in the retriangulated mesh;
/// `around` is what [`check_vertex_tiles`] found (meeting points, pinches).
fn check_tiles(
    r: &mut Report,
    tm: &TiledMesh,
    around: &TilesAround,
    tiling: &Tiling,
    cut_ratio: f64,
) {
    let mut borders = trace_borders(r, tm, around);
    check_disks(r, tm, around, &mut borders);
    let cuts = check_cuts(r, tm, &mut borders.cut_edges);
    r.cuts = cuts.len.len();
    check_boundary_arcs(r, tm, tiling, &mut borders.boundary_edges);
    if cut_ratio > 0.0 {
        count_cut_ratio_failures(r, tm, around, &cuts, &borders.perimeter, cut_ratio);
        check_cut_ratio_count(r, tiling, cut_ratio);
    }
}

/// The tiles around each retriangulated vertex, each once (CSR over the
/// vertices). An entry, a tile at a vertex, is a "tile corner".
struct TilesAround {
    offset: Vec<u32>,
    tile: Vec<TileId>,
    /// Per tile, the number of vertices it has.
    vertices_per_tile: Vec<i64>,
}

impl TilesAround {
    fn of(&self, v: VertexId) -> &[TileId] {
        &self.tile[self.offset[v.idx()] as usize..self.offset[v.idx() + 1] as usize]
    }

    /// The tile corner of tile `t` at `v`, if `t` is around `v`.
    fn corner(&self, v: VertexId, t: TileId) -> Option<u32> {
        let (lo, hi) = (
            self.offset[v.idx()] as usize,
            self.offset[v.idx() + 1] as usize,
        );
        (lo..hi).find(|&i| self.tile[i] == t).map(|i| i as u32)
    }

    fn corner_count(&self) -> usize {
        self.tile.len()
    }
}

/// A tile around a vertex and its number of fans there (runs of consecutive
/// faces in it).
struct TileFans {
    tile: TileId,
    fans: u32,
}

/// At every vertex: each tile around it forms one fan (no pinch), and at most
/// three tiles meet (two on the mesh boundary).
/// `rings`: the retriangulated mesh's, `face_tile` below `tiles`.
fn check_vertex_tiles(
    r: &mut Report,
    rings: &impl AroundVertices,
    face_tile: &[TileId],
    tiles: usize,
) -> TilesAround {
    let nv = rings.vertex_count();
    let mut around = TilesAround {
        offset: vec![0u32; nv + 1],
        tile: Vec::new(),
        vertices_per_tile: vec![0i64; tiles],
    };
    let mut fans: Vec<TileFans> = Vec::new();
    let mut ring_tiles: Vec<TileId> = Vec::new();
    for v in 0..nv {
        // The faces around a vertex are anywhere in the list: their tiles
        // are asked for a few vertices ahead.
        if v + 4 < nv {
            for f in rings.ring_faces(VertexId::from(v + 4)) {
                prefetch(face_tile, f.idx());
            }
        }
        let vid = VertexId::from(v);
        around.offset[v] = around.tile.len() as u32;
        tile_fans_at(rings, face_tile, vid, &mut ring_tiles, &mut fans);
        for &TileFans {
            tile: t,
            fans: runs,
        } in &fans
        {
            if runs > 1 {
                r.fail(format!(
                    "tile {t} is pinched at retriangulated vertex {v} ({runs} fans)"
                ));
            }
            around.vertices_per_tile[t.idx()] += 1;
            around.tile.push(t);
        }
        let open = rings.is_boundary_vertex(vid);
        let limit = if open { 2 } else { 3 };
        if fans.len() > limit {
            r.fail(format!(
                "{} tiles meet at retriangulated vertex {v} ({} vertex; at most {limit} allowed)",
                fans.len(),
                if open { "a boundary" } else { "an interior" }
            ));
        }
    }
    around.offset[nv] = around.tile.len() as u32;
    around
}

/// The tiles of the faces around `v`, in ring order of first sight, each with
/// its number of fans; `ring_tiles` is scratch.
fn tile_fans_at(
    rings: &impl AroundVertices,
    face_tile: &[TileId],
    v: VertexId,
    ring_tiles: &mut Vec<TileId>,
    fans: &mut Vec<TileFans>,
) {
    ring_tiles.clear();
    fans.clear();
    ring_tiles.extend(
        rings
            .ring_faces(v)
            .iter()
            .filter(|f| f.is_valid())
            .map(|f| face_tile[f.idx()]),
    );
    let n = ring_tiles.len();
    let open = rings.is_boundary_vertex(v);
    for i in 0..n {
        let starts = if open {
            i == 0 || ring_tiles[i - 1] != ring_tiles[i]
        } else {
            ring_tiles[(i + n - 1) % n] != ring_tiles[i]
        };
        match fans.iter_mut().find(|x| x.tile == ring_tiles[i]) {
            Some(x) => x.fans += starts as u32,
            None => fans.push(TileFans {
                tile: ring_tiles[i],
                fans: starts as u32,
            }),
        }
    }
    if !open && fans.len() == 1 {
        fans[0].fans = 1; // the whole ring in one tile
    }
}

/// An edge between two tiles: the tiles (smaller first), its ends, its length.
struct CutEdge {
    tiles: [TileId; 2],
    a: VertexId,
    b: VertexId,
    len: f64,
    edge: EdgeId,
}

/// An edge on the mesh boundary, in `tile`.
struct BoundaryEdge {
    tile: TileId,
    a: VertexId,
    b: VertexId,
}

/// What the edges of the retriangulated mesh say about the tiles.
struct Borders {
    /// Per tile, its edges (inside it or on its border).
    edges_per_tile: Vec<i64>,
    /// Joins the two tile corners of every border edge of a tile.
    border_loops: UnionFind,
    /// Per tile corner, whether it is on a border edge of its tile.
    on_border: Vec<bool>,
    /// Per tile, the length of its border.
    perimeter: Vec<f64>,
    cut_edges: Vec<CutEdge>,
    boundary_edges: Vec<BoundaryEdge>,
}

/// Sorts every edge: inside a tile, between two tiles (a cut edge, on the
/// border of both), or on the mesh boundary (on its tile's border).
fn trace_borders(r: &mut Report, tm: &TiledMesh, around: &TilesAround) -> Borders {
    let conn = tm.conn;
    let ftile = tm.face_tile;
    let mut borders = Borders {
        edges_per_tile: vec![0i64; tm.tiles],
        border_loops: UnionFind::new(around.corner_count()),
        on_border: vec![false; around.corner_count()],
        perimeter: vec![0.0f64; tm.tiles],
        cut_edges: Vec::new(),
        // One boundary edge per boundary loop vertex: no room to grow.
        boundary_edges: Vec::with_capacity(conn.boundary_loops().vertex_count()),
    };
    let (ends, faces) = (conn.edge_list(), conn.edge_face_list());
    let n = ends.len();
    for e in 0..n {
        // An edge's faces are anywhere in the list: their tiles are asked
        // for a few edges ahead.
        if e + 8 < n {
            for f in faces[e + 8] {
                prefetch(ftile, f.idx());
            }
        }
        let [a, b] = ends[e];
        let [f1, f2] = faces[e];
        let e = EdgeId::from(e);
        // Only a border edge's length counts (most edges are inside a tile).
        let len = || edge_len(tm.mesh, a, b);
        if !f2.is_valid() {
            let tile = ftile[f1.idx()];
            let len = len();
            borders.add_border_edge(r, around, tile, [a, b], len);
            borders.boundary_edges.push(BoundaryEdge { tile, a, b });
        } else if ftile[f1.idx()] == ftile[f2.idx()] {
            borders.edges_per_tile[ftile[f1.idx()].idx()] += 1;
        } else {
            let (t1, t2) = (ftile[f1.idx()], ftile[f2.idx()]);
            let len = len();
            borders.add_border_edge(r, around, t1, [a, b], len);
            borders.add_border_edge(r, around, t2, [a, b], len);
            borders.cut_edges.push(CutEdge {
                tiles: [t1.min(t2), t1.max(t2)],
                a,
                b,
                len,
                edge: e,
            });
        }
    }
    borders
}

impl Borders {
    /// Counts the border edge `[a, b]` of tile `t`: its two tile corners are
    /// on one border loop.
    fn add_border_edge(
        &mut self,
        r: &mut Report,
        around: &TilesAround,
        t: TileId,
        [a, b]: [VertexId; 2],
        len: f64,
    ) {
        self.edges_per_tile[t.idx()] += 1;
        let (Some(ia), Some(ib)) = (around.corner(a, t), around.corner(b, t)) else {
            r.fail(format!(
                "edge ({a}, {b}) of tile {t} has a corner outside it"
            ));
            return;
        };
        self.on_border[ia as usize] = true;
        self.on_border[ib as usize] = true;
        self.border_loops.union(ia, ib);
        self.perimeter[t.idx()] += len;
    }
}

/// Every tile is a disk: one piece, Euler characteristic 1, one boundary
/// loop. The loops' union-find joins corners of one tile only, so a tile's
/// loops are its border corners that are their own root.
///
/// One piece without a search over the faces: with no tile pinched at any
/// vertex (checked before, a failure of its own), each piece of a tile is a
/// surface, either with border loops of its own or closed; a closed piece
/// has both faces of each of its edges, so it is a whole component of the
/// mesh. A tile with one loop is therefore in one piece unless it holds a
/// whole component of the mesh beside other faces.
fn check_disks(r: &mut Report, tm: &TiledMesh, around: &TilesAround, borders: &mut Borders) {
    let nt = tm.tiles;
    let mut faces_per_tile = vec![0i64; nt];
    for t in tm.face_tile {
        faces_per_tile[t.idx()] += 1;
    }
    let apart = whole_components_apart(tm, &faces_per_tile);
    let mut loops = vec![0u32; nt];
    for (i, &t) in around.tile.iter().enumerate() {
        if borders.on_border[i] && borders.border_loops.find(i as u32) == i as u32 {
            loops[t.idx()] += 1;
        }
    }
    for t in 0..nt {
        let chi = around.vertices_per_tile[t] - borders.edges_per_tile[t] + faces_per_tile[t];
        if faces_per_tile[t] == 0 {
            r.fail(format!(
                "tile {t} has no triangle in the retriangulated mesh"
            ));
        } else if apart[t] != 0 || chi != 1 || loops[t] != 1 {
            r.fail(format!(
                "tile {t} is not a disk: Euler characteristic {chi}, {} boundary loops, \
                 {} whole components of the mesh apart from its other faces",
                loops[t], apart[t]
            ));
        }
    }
}

/// Per tile, the components of the mesh all of whose faces are in it while
/// it has faces elsewhere too.
fn whole_components_apart(tm: &TiledMesh, faces_per_tile: &[i64]) -> Vec<u32> {
    // Below every tile id (checked before to be below the tile count).
    const NONE: u32 = u32::MAX;
    const MIXED: u32 = u32::MAX - 1;
    let nc = tm.conn.component_count();
    // Per component, its faces and their one tile (MIXED: several).
    let mut faces = vec![0i64; nc];
    let mut tile = vec![NONE; nc];
    for (f, t) in tm.face_tile.iter().enumerate() {
        let c = tm.conn.face_component(FaceId::from(f)).idx();
        faces[c] += 1;
        if tile[c] != t.0 {
            tile[c] = if tile[c] == NONE { t.0 } else { MIXED };
        }
    }
    let mut apart = vec![0u32; faces_per_tile.len()];
    for (c, &t) in tile.iter().enumerate() {
        if t != MIXED && t != NONE && faces_per_tile[t as usize] > faces[c] {
            apart[t as usize] += 1;
        }
    }
    apart
}

/// The cuts: per pair of tiles, each connected piece of their shared edges.
struct Cuts {
    /// Per cut, its length.
    len: Vec<f64>,
    /// Per cut, its two tiles (smaller first).
    tiles: Vec<[TileId; 2]>,
    /// The cut of each cut edge.
    of_edge: CutOfEdge,
}

/// The cut through each edge: an array over every edge where cut edges are
/// at least a quarter of them (the triangle soup's retriangulation: the
/// edges from each face's centre to its sides' midpoints, looked up around
/// each of its 400 k triple points), else the cut edges alone, sorted,
/// where such an array would be mostly empty (the verifier's peak holds
/// it: 9 MB of the scan-like case's).
enum CutOfEdge {
    Every(Vec<CutId>),
    Sorted(Vec<(EdgeId, CutId)>),
}

impl Cuts {
    /// The cut through `e`, `INVALID` if none.
    fn of(&self, e: EdgeId) -> CutId {
        match &self.of_edge {
            CutOfEdge::Every(cut) => cut[e.idx()],
            CutOfEdge::Sorted(by_edge) => by_edge
                .binary_search_by_key(&e, |&(x, _)| x)
                .map_or(CutId::INVALID, |i| by_edge[i].1),
        }
    }
}

/// Two tiles share at most one cut, and every cut is an arc with two ends.
/// Cuts are numbered by pair of tiles, then by their smallest end.
fn check_cuts(r: &mut Report, tm: &TiledMesh, cut_edges: &mut [CutEdge]) -> Cuts {
    cut_edges.sort_unstable_by_key(|x| (x.tiles, x.edge));
    let mut cuts = Cuts {
        len: Vec::new(),
        tiles: Vec::new(),
        // 4 bytes per edge against 8 per cut edge (and a search per look).
        of_edge: if 4 * cut_edges.len() >= tm.conn.edge_count() {
            CutOfEdge::Every(vec![CutId::INVALID; tm.conn.edge_count()])
        } else {
            CutOfEdge::Sorted(Vec::with_capacity(cut_edges.len()))
        },
    };
    let mut pieces = PairPieces::new(tm.conn.vertex_count());
    for group in cut_edges.chunk_by(|x, y| x.tiles == y.tiles) {
        let pair = group[0].tiles;
        pieces.split(group);
        if pieces.roots.len() > 1 {
            r.fail(format!(
                "tiles {} and {} share {} cuts",
                pair[0],
                pair[1],
                pieces.roots.len()
            ));
        }
        let first_cut = cuts.len.len();
        for i in 0..pieces.roots.len() {
            check_arc(r, pair, pieces.degrees_of(i));
            cuts.len.push(0.0);
            cuts.tiles.push(pair);
        }
        for (i, e) in group.iter().enumerate() {
            let k = first_cut + pieces.piece_of(i);
            cuts.len[k] += e.len;
            match &mut cuts.of_edge {
                CutOfEdge::Every(cut) => cut[e.edge.idx()] = CutId::from(k),
                CutOfEdge::Sorted(by_edge) => by_edge.push((e.edge, CutId::from(k))),
            }
        }
        pieces.forget_ends();
    }
    if let CutOfEdge::Sorted(by_edge) = &mut cuts.of_edge {
        by_edge.sort_unstable();
    }
    cuts
}

/// A piece of the edges between tiles `pair`, given by its vertices'
/// degrees, is an arc: two ends, no branching.
fn check_arc(r: &mut Report, pair: [TileId; 2], degrees: &[u32]) {
    let ones = degrees.iter().filter(|&&x| x == 1).count();
    if degrees.iter().any(|&x| x > 2) || ones != 2 {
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
}

/// The edges between one pair of tiles as a graph on their ends, split into
/// connected pieces. Scratch reused across pairs: each pair costs its size.
struct PairPieces {
    /// Per mesh vertex, its index among the pair's ends (`u32::MAX`: none).
    local_id: Vec<u32>,
    /// The pair's ends, by index.
    ends: Vec<u32>,
    degree: Vec<u32>,
    edges: Vec<[u32; 2]>,
    uf: UnionFind,
    /// Per end, the root of its piece.
    root: Vec<u32>,
    /// The distinct roots, sorted: piece `i` has root `roots[i]`.
    roots: Vec<u32>,
    /// The degrees of one piece's ends (scratch of `degrees_of`).
    piece_degrees: Vec<u32>,
}

impl PairPieces {
    fn new(vertex_count: usize) -> Self {
        PairPieces {
            local_id: vec![u32::MAX; vertex_count],
            ends: Vec::new(),
            degree: Vec::new(),
            edges: Vec::new(),
            uf: UnionFind::new(0),
            root: Vec::new(),
            roots: Vec::new(),
            piece_degrees: Vec::new(),
        }
    }

    /// The index of end `v`, made on its first sight.
    fn local(&mut self, v: VertexId) -> u32 {
        if self.local_id[v.idx()] == u32::MAX {
            self.local_id[v.idx()] = self.ends.len() as u32;
            self.ends.push(v.0);
            self.degree.push(0);
        }
        self.local_id[v.idx()]
    }

    /// Splits the edges of one pair into pieces.
    fn split(&mut self, group: &[CutEdge]) {
        self.ends.clear();
        self.degree.clear();
        self.edges.clear();
        for e in group {
            let (ia, ib) = (self.local(e.a), self.local(e.b));
            self.degree[ia as usize] += 1;
            self.degree[ib as usize] += 1;
            self.edges.push([ia, ib]);
        }
        self.uf.0.clear();
        self.uf.0.extend(0..self.degree.len() as u32);
        for &[ia, ib] in &self.edges {
            self.uf.union(ia, ib);
        }
        self.root.clear();
        self.root
            .extend((0..self.degree.len() as u32).map(|i| self.uf.find(i)));
        self.roots.clear();
        self.roots.extend_from_slice(&self.root);
        self.roots.sort_unstable();
        self.roots.dedup();
    }

    /// The degrees of the ends of piece `i`.
    fn degrees_of(&mut self, i: usize) -> &[u32] {
        let root = self.roots[i];
        self.piece_degrees.clear();
        self.piece_degrees.extend(
            (0..self.degree.len())
                .filter(|&k| self.root[k] == root)
                .map(|k| self.degree[k]),
        );
        &self.piece_degrees
    }

    /// The piece of the group's edge `i` (of the last [`Self::split`]).
    fn piece_of(&self, i: usize) -> usize {
        let root = self.root[self.edges[i][0] as usize];
        self.roots
            .binary_search(&root)
            .expect("the roots are every end's root, sorted")
    }

    /// Clears the ends' indices for the next pair.
    fn forget_ends(&mut self) {
        for &v in &self.ends {
            self.local_id[v as usize] = u32::MAX;
        }
    }
}

/// A tile touching the mesh boundary does so along one arc that holds its seed.
fn check_boundary_arcs(
    r: &mut Report,
    tm: &TiledMesh,
    tiling: &Tiling,
    boundary_edges: &mut [BoundaryEdge],
) {
    boundary_edges.sort_unstable_by_key(|x| x.tile);
    // Per vertex, its count of boundary edges in the current group (scratch).
    let mut degree = vec![0u32; tm.conn.vertex_count()];
    for group in boundary_edges.chunk_by(|x, y| x.tile == y.tile) {
        let t = group[0].tile;
        for e in group {
            degree[e.a.idx()] += 1;
            degree[e.b.idx()] += 1;
        }
        let mut ones = 0usize;
        for e in group {
            ones += (degree[e.a.idx()] == 1) as usize + (degree[e.b.idx()] == 1) as usize;
        }
        let arcs = ones / 2 + usize::from(ones == 0);
        if ones != 2 {
            r.fail(format!(
                "tile {t} meets the mesh boundary along {arcs} {}",
                if ones == 0 { "closed loop(s)" } else { "arcs" }
            ));
        }
        if !seed_on_boundary(tm.mesh, tiling, t, &degree) {
            r.fail(format!(
                "tile {t} meets the mesh boundary but its seed is not on it"
            ));
        }
        for e in group {
            degree[e.a.idx()] = 0;
            degree[e.b.idx()] = 0;
        }
    }
}

/// Whether the seed of tile `t` (a vertex, or a face for the face-based
/// method) touches the boundary edges counted in `degree`.
fn seed_on_boundary(m: &TriMesh, tiling: &Tiling, t: TileId, degree: &[u32]) -> bool {
    match tiling.method {
        Method::VertexBased => degree[tiling.seeds.vertices()[t.idx()].idx()] > 0,
        Method::FaceBased => {
            let f = tiling.seeds.faces()[t.idx()];
            let tri = m.triangles[f.idx()];
            tri.iter().any(|&v| degree[v as usize] > 0)
        }
    }
}

/// Condition (5): at every triple point, each tile's two cuts there must be
/// longer together than `cut_ratio` of its perimeter. Counts the clear
/// failures and those within rounding of the threshold.
fn count_cut_ratio_failures(
    r: &mut Report,
    tm: &TiledMesh,
    around: &TilesAround,
    cuts: &Cuts,
    perimeter: &[f64],
    cut_ratio: f64,
) {
    let mut cuts_here: Vec<CutId> = Vec::new();
    let mut mine: Vec<CutId> = Vec::new();
    for v in 0..tm.conn.vertex_count() {
        let vid = VertexId::from(v);
        if around.of(vid).len() != 3 || tm.conn.is_boundary_vertex(vid) {
            continue;
        }
        cuts_here.clear();
        cuts_here.extend(
            tm.conn
                .ring_edges(vid)
                .map(|e| cuts.of(e))
                .filter(|c| c.is_valid()),
        );
        for &t in around.of(vid) {
            mine.clear();
            mine.extend(
                cuts_here
                    .iter()
                    .copied()
                    .filter(|c| cuts.tiles[c.idx()].contains(&t)),
            );
            if mine.len() != 2 || perimeter[t.idx()] <= 0.0 {
                continue;
            }
            let ratio = (cuts.len[mine[0].idx()] + cuts.len[mine[1].idx()]) / perimeter[t.idx()];
            if ratio <= cut_ratio * (1.0 - 1e-9) {
                r.cut_ratio_violations += 1;
            } else if ratio <= cut_ratio * (1.0 + 1e-9) {
                r.cut_ratio_borderline += 1;
            }
        }
    }
}

/// At the tiling's own cut ratio, the failures found are those it reports
/// (within the borderline cases); at another, none is allowed.
fn check_cut_ratio_count(r: &mut Report, tiling: &Tiling, cut_ratio: f64) {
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

/// The base mesh: a manifold simplicial surface like the input.
fn check_base(
    r: &mut Report,
    mesh: &TriMesh,
    tiling: &Tiling,
    topo_in: &[ComponentTopology],
) -> Checked {
    let base = &tiling.base;
    let nt = tiling.tile_count();
    if base.positions.len() != nt {
        r.fail(format!(
            "the base mesh has {} vertices for {} tiles",
            base.positions.len(),
            nt
        ));
        return Err(Stop);
    }
    match tiling.method {
        Method::FaceBased => check_face_based_base(r, mesh, tiling),
        Method::VertexBased => check_vertex_based_base(r, mesh, tiling)?,
    }
    let conn_b = validated(
        r,
        base,
        "the base mesh is not a manifold simplicial surface",
    )?;
    if let Some(t) = (0..nt).find(|&t| conn_b.is_unreferenced(VertexId::from(t))) {
        r.fail(format!("base vertex {t} is in no base triangle"));
    }
    check_topology(r, "the base mesh's", topology::components(&conn_b), topo_in);
    Ok(())
}

/// A vertex-based base mesh: vertices at the seeds, a triangle for every input
/// triangle whose corners lie in three tiles, on those tiles.
fn check_vertex_based_base(r: &mut Report, mesh: &TriMesh, tiling: &Tiling) -> Checked {
    let base = &tiling.base;
    for (t, &s) in tiling.seeds.vertices().iter().enumerate() {
        if base.positions[t] != mesh.positions[s.idx()] {
            r.fail(format!("base vertex {t} is not at its seed {s}"));
        }
    }
    let sources = tiling.triple_points.in_faces();
    if sources.len() != base.triangles.len() {
        r.fail("the base mesh's face sources are missing".into());
        return Err(Stop);
    }
    for (i, (bt, f)) in base.triangles.iter().zip(sources).enumerate() {
        // An input triangle that does not exist has no tiles (u32::MAX).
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
    Ok(())
}
/// A face-based base mesh: vertices at the centroids of the seed faces, a
/// triangle for every vertex where three tiles meet, on those three tiles.
fn check_face_based_base(r: &mut Report, mesh: &TriMesh, tiling: &Tiling) {
    for (t, &s) in tiling.seeds.faces().iter().enumerate() {
        if tiling.base.positions[t] != mesh.face_centroid(s) {
            r.fail(format!(
                "base vertex {t} is not at the centroid of its seed face {s}"
            ));
        }
    }
    if tiling.triple_points.at_vertices().len() != tiling.base.triangles.len() {
        r.fail("the base mesh's vertex sources are missing".into());
        return;
    }
    // The faces at each vertex (one array for all), their tiles gathered
    // into one scratch list reused for every base triangle.
    let nv = mesh.positions.len();
    let faces = crate::connectivity::VertexFaces::build(nv, &mesh.triangles);
    let mut tiles: Vec<u32> = Vec::new();
    for (i, (bt, v)) in tiling
        .base
        .triangles
        .iter()
        .zip(tiling.triple_points.at_vertices())
        .enumerate()
    {
        if v.idx() >= nv {
            r.fail(format!(
                "base triangle {i} comes from vertex {v}, which does not exist"
            ));
            continue;
        }
        tiles.clear();
        tiles.extend(
            faces
                .of(v.idx())
                .iter()
                .map(|f| tiling.face_tile[f.idx()].0),
        );
        tiles.sort_unstable();
        tiles.dedup();
        let mut want = *bt;
        want.sort_unstable();
        if tiles[..] != want[..] {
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
    let retri = &tiling.retriangulated;
    if retri.positions.len() != mesh.positions.len() + tiling.new_vertex_source.len()
        || tiling.retriangulated_face_source.len() != retri.triangles.len()
    {
        r.fail("the retriangulated mesh's vertex or face sources are missing".into());
        return;
    }
    check_new_vertices(r, mesh, tiling);
    check_source_faces_covered(r, mesh, tiling);
}

/// Every new vertex is at its source.
fn check_new_vertices(r: &mut Report, mesh: &TriMesh, tiling: &Tiling) {
    let nv = mesh.positions.len();
    let nf = mesh.triangles.len();
    let pos = &mesh.positions;
    for (i, src) in tiling.new_vertex_source.iter().enumerate() {
        let want = match *src {
            NewVertex::EdgeMidpoint(a, b) if a.idx() < nv && b.idx() < nv => {
                midpoint(pos[a.idx()], pos[b.idx()])
            }
            NewVertex::FaceCentroid(f) if f.idx() < nf => mesh.face_centroid(f),
            _ => {
                r.fail(format!(
                    "new vertex {} has a source outside the input",
                    nv + i
                ));
                continue;
            }
        };
        let got = tiling.retriangulated.positions[nv + i];
        if (got - want).length() > 1e-12 * (1.0 + want.length()) {
            r.fail(format!(
                "new vertex {} is not at its source {src:?}",
                nv + i
            ));
        }
    }
}

/// Barycentric coordinates, in sixths, of retriangulated vertex `v` in input
/// face `f`; `None` if `v` is not a corner, edge midpoint or centroid of `f`.
fn barycentric_sixths(mesh: &TriMesh, tiling: &Tiling, f: usize, v: u32) -> Option<[i64; 3]> {
    let nv = mesh.positions.len();
    let corner = |x: VertexId| mesh.corner_slot(FaceId::from(f), x);
    if (v as usize) < nv {
        let k = corner(VertexId(v))?;
        let mut b = [0; 3];
        b[k] = 6;
        return Some(b);
    }
    match tiling.new_vertex_source[v as usize - nv] {
        NewVertex::EdgeMidpoint(a, c) => {
            let (i, j) = (corner(a)?, corner(c)?);
            let mut b = [0; 3];
            b[i] = 3;
            b[j] = 3;
            Some(b)
        }
        NewVertex::FaceCentroid(g) if g.idx() == f => Some([2, 2, 2]),
        NewVertex::FaceCentroid(_) => None,
    }
}

/// The retriangulated triangles of each input face cover it once, oriented
/// like it.
fn check_source_faces_covered(r: &mut Report, mesh: &TriMesh, tiling: &Tiling) {
    let nf = mesh.triangles.len();
    let bary = |f: usize, v: u32| barycentric_sixths(mesh, tiling, f, v);
    // Twice the areas in sixths, summed per input face (36 when covered
    // once). An i32 per face (the verifier's peak holds it): a sum that
    // would overflow sticks at `i32::MIN`, which is not 36 either.
    let mut area = vec![0i32; nf];
    for (k, (tri, src)) in tiling
        .retriangulated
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
        if area[f] != i32::MIN {
            area[f] = i32::try_from(a2)
                .ok()
                .and_then(|a2| area[f].checked_add(a2))
                .unwrap_or(i32::MIN);
        }
    }
    if let Some(f) = (0..nf).find(|&f| area[f] != 36) {
        r.fail(format!(
            "the retriangulated triangles of input face {f} do not cover it exactly once"
        ));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;
    use crate::tiling::Options;

    /// With its checks side by side (as on large meshes), the verifier
    /// reports what it reports in one thread, failures in the same order.
    #[test]
    fn reports_are_the_same_with_checks_side_by_side() {
        let m = shapes::torus(24, 10, 1.0, 0.4);
        let good = crate::tile(&m, &Options::default()).unwrap();
        let mut moved = good.clone();
        let v = (0..m.positions.len())
            .find(|&v| !moved.seeds.vertices().contains(&VertexId::from(v)))
            .unwrap();
        moved.vertex_tile[v] = TileId((moved.vertex_tile[v].0 + 1) % moved.stats.tiles);
        let mut merged = good.clone();
        for x in merged.retriangulated_face_tile.iter_mut() {
            if x.0 == 1 {
                *x = TileId(0);
            }
        }
        let mut torn = good.clone();
        torn.retriangulated.triangles.pop();
        // Failures of the subdivision (one thread) and of the tiles' (5)
        // count (the other) together: the order is the one-thread order.
        let mut shifted = good.clone();
        shifted.retriangulated.positions[m.positions.len()].x += 1e-3;
        shifted.stats.cut_ratio_violations += 1;
        for (name, t) in [
            ("good", good),
            ("moved", moved),
            ("merged", merged),
            ("torn", torn),
            ("shifted, (5) miscounted", shifted),
        ] {
            let one = crate::parallel::with_parts(1, || verify(&m, &t));
            let two = crate::parallel::with_parts(2, || verify(&m, &t));
            assert_eq!(one.failures, two.failures, "{name}");
            assert_eq!((one.cuts, one.tiles), (two.cuts, two.tiles), "{name}");
            assert_eq!(
                (
                    one.cut_ratio_violations,
                    one.cut_ratio_borderline,
                    &one.input
                ),
                (
                    two.cut_ratio_violations,
                    two.cut_ratio_borderline,
                    &two.input
                ),
                "{name}"
            );
            assert_eq!(one.is_ok(), name == "good", "{name}: {one}");
        }
    }
}
