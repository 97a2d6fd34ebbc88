//! The verifier must catch broken results: each test breaks one output.
mod common;
use common::check;
use vtile::{verify, Options, TileId};
use vtile_shapes as shapes;

fn good() -> (vtile::TriMesh, vtile::Tiling) {
    let m = shapes::torus(32, 12, 1.0, 0.4);
    let t = check("torus", &m, &Options::default());
    (m, t)
}

fn fails(m: &vtile::TriMesh, t: &vtile::Tiling, what: &str) {
    let r = verify(m, t);
    assert!(!r.is_ok(), "the verifier accepted a result with {what}");
}

#[test]
fn moved_vertex_tile_is_caught() {
    let (m, mut t) = good();
    // Move one non-seed vertex to another tile without touching the rest.
    let v = (0..m.positions.len())
        .find(|&v| !t.seeds.vertices().contains(&vtile::VertexId(v as u32)))
        .unwrap();
    t.vertex_tile[v] = TileId((t.vertex_tile[v].0 + 1) % t.stats.tiles);
    fails(&m, &t, "a vertex in another tile than its triangles");
}

#[test]
fn merged_tiles_are_caught() {
    let (m, mut t) = good();
    // Relabel tile 1 as tile 0 everywhere: tile 0 is then no longer a disk or
    // shares several cuts; tile 1 is empty.
    for x in t
        .vertex_tile
        .iter_mut()
        .chain(t.retriangulated_face_tile.iter_mut())
    {
        if x.0 == 1 {
            *x = TileId(0);
        }
    }
    fails(&m, &t, "two tiles merged");
}

#[test]
fn broken_base_mesh_is_caught() {
    let (m, mut t) = good();
    let tri = t.base.triangles[0];
    t.base.triangles.push([tri[1], tri[0], tri[2]]);
    let vtile::TriplePoints::InFaces(sources) = &mut t.triple_points else {
        panic!("a vertex-based tiling")
    };
    sources.push(sources[0]);
    fails(&m, &t, "a doubled base triangle");
    let (m, mut t) = good();
    t.base.triangles.pop();
    let vtile::TriplePoints::InFaces(sources) = &mut t.triple_points else {
        panic!("a vertex-based tiling")
    };
    sources.pop();
    fails(&m, &t, "a missing base triangle");
}

#[test]
fn moved_input_vertex_is_caught() {
    let (m, mut t) = good();
    t.retriangulated.positions[3].x += 1e-9;
    fails(&m, &t, "a moved input vertex");
}

#[test]
fn dropped_triangle_is_caught() {
    let (m, mut t) = good();
    t.retriangulated.triangles.pop();
    t.retriangulated_face_tile.pop();
    fails(&m, &t, "a dropped retriangulated triangle");
}

#[test]
fn wrong_condition_5_count_is_caught() {
    let (m, mut t) = good();
    t.stats.cut_ratio_violations += 3;
    fails(&m, &t, "a wrong count of condition (5) failures");
}

#[test]
fn interior_seed_on_boundary_tile_is_caught() {
    let m = shapes::disc(6, 24);
    let mut t = check("disc", &m, &Options::default());
    // Claim an interior vertex of tile 0 as its seed.
    let boundary = common::boundary_vertices(&m);
    let v = (0..m.positions.len())
        .find(|&v| t.vertex_tile[v].0 == 0 && !boundary[v])
        .unwrap();
    let vtile::Seeds::Vertices(seeds) = &mut t.seeds else {
        panic!("a vertex-based tiling")
    };
    seeds[0] = vtile::VertexId(v as u32);
    t.base.positions[0] = m.positions[v];
    fails(&m, &t, "a boundary tile with an interior seed");
}

#[test]
fn a_retriangulation_that_is_not_a_subdivision_is_caught() {
    let (m, t) = good();
    let nv = m.positions.len();
    let mut flipped = t.clone();
    flipped.retriangulated.triangles[0].swap(0, 1);
    let mut sources = t.clone();
    sources
        .retriangulated_face_source
        .iter_mut()
        .for_each(|f| *f = vtile::FaceId(0));
    let mut moved = t.clone();
    moved.retriangulated.positions[nv].x += 1e9;
    for (what, bad) in [
        ("a flipped triangle", flipped),
        ("wrong face sources", sources),
        ("a moved midpoint", moved),
    ] {
        assert!(
            !vtile::verify_at_cut_ratio(&m, &bad, 0.0).is_ok(),
            "the verifier accepted {what}"
        );
    }
}

#[test]
fn seeds_of_the_other_method_are_caught() {
    let (m, mut t) = good();
    t.seeds = vtile::Seeds::Faces(
        t.seeds
            .vertices()
            .iter()
            .map(|v| vtile::FaceId(v.0))
            .collect(),
    );
    fails(&m, &t, "face seeds in a vertex-based tiling");
}

#[test]
fn swapped_face_tiles_are_caught() {
    let (m, mut t) = good();
    let ft = &mut t.retriangulated_face_tile;
    let j = (1..ft.len()).find(|&j| ft[j] != ft[0]).unwrap();
    ft.swap(0, j);
    fails(&m, &t, "two retriangulated triangles in each other's tile");
}

#[test]
fn a_face_based_island_is_caught() {
    let m = shapes::torus(32, 12, 1.0, 0.4);
    let mut t = check(
        "torus",
        &m,
        &Options::default().with_method(vtile::Method::FaceBased),
    );
    // Move a face none of whose corners touches tile 0 into tile 0: the
    // earlier checks all pass, tile 0 is then in two pieces.
    let mut near_0 = vec![false; m.positions.len()];
    for (tri, tile) in m.triangles.iter().zip(&t.face_tile) {
        if tile.0 == 0 {
            tri.iter().for_each(|&v| near_0[v as usize] = true);
        }
    }
    let f = (0..m.triangles.len())
        .find(|&f| {
            !t.seeds.faces().contains(&vtile::FaceId(f as u32))
                && m.triangles[f].iter().all(|&v| !near_0[v as usize])
        })
        .unwrap();
    t.face_tile[f] = TileId(0);
    t.retriangulated_face_tile[f] = TileId(0);
    let r = verify(&m, &t);
    assert!(
        r.failures
            .iter()
            .any(|x| x.starts_with("tile 0 is not a disk")),
        "{r}"
    );
}

/// A tile that holds, beside its disk, a whole closed component of the mesh
/// (a torus: Euler characteristic 0, no border) has one border loop and the
/// Euler characteristic of a disk: only its second piece tells.
#[test]
fn a_whole_closed_component_in_another_tile_is_caught() {
    let a = shapes::torus(32, 12, 1.0, 0.4);
    let b = shapes::torus(12, 6, 0.3, 0.1);
    let t = check("torus", &a, &Options::default());
    let (nva, nfa) = (a.positions.len() as u32, a.triangles.len() as u32);
    let nvb = b.positions.len() as u32;
    let mut m = a.clone();
    m.append(&b);
    // The tiling of `a`, with every vertex and face of `b` in tile 0: the
    // retriangulated mesh's new vertices move up past `b`'s.
    let mut u = t.clone();
    u.vertex_tile.extend(vec![TileId(0); nvb as usize]);
    u.face_tile.extend(vec![TileId(0); b.triangles.len()]);
    let shift = |v: u32| if v < nva { v } else { v + nvb };
    let mut retri = m.clone();
    retri.triangles = t
        .retriangulated
        .triangles
        .iter()
        .map(|tri| tri.map(shift))
        .collect();
    retri.triangles.extend(&m.triangles[nfa as usize..]);
    retri
        .positions
        .extend_from_slice(&t.retriangulated.positions[nva as usize..]);
    u.retriangulated = retri;
    u.retriangulated_face_tile
        .extend(vec![TileId(0); b.triangles.len()]);
    u.retriangulated_face_source
        .extend((nfa..nfa + b.triangles.len() as u32).map(vtile::FaceId));
    let r = verify(&m, &u);
    assert!(
        r.failures
            .iter()
            .any(|x| x.starts_with("tile 0 is not a disk")
                && x.ends_with("1 whole components of the mesh apart from its other faces")),
        "{r}"
    );
}

#[test]
fn a_face_based_base_triangle_off_its_triple_point_is_caught() {
    let m = shapes::torus(32, 12, 1.0, 0.4);
    let good = check(
        "torus",
        &m,
        &Options::default().with_method(vtile::Method::FaceBased),
    );
    let says = |t: &vtile::Tiling, what: &str| {
        let r = verify(&m, t);
        assert!(
            r.failures.iter().any(|f| f.contains(what)),
            "expected '{what}': {r}"
        );
    };
    // A base triangle on other tiles than meet at its vertex.
    let mut t = good.clone();
    let tiles = t.stats.tiles;
    let bt = &mut t.base.triangles[0];
    bt[0] = (0..tiles).find(|x| !bt.contains(x)).unwrap();
    says(&t, "base triangle 0 is not the triple point at vertex");
    // Its triple point at a vertex that does not exist.
    let mut t = good.clone();
    let vtile::TriplePoints::AtVertices(at) = &mut t.triple_points else {
        panic!("a face-based tiling")
    };
    at[0] = vtile::VertexId(m.positions.len() as u32);
    says(&t, "base triangle 0 comes from vertex");
}

/// The input's invariants the report carries (what the command line writes
/// to report.json) are those `summarize` counts, on every family.
#[test]
fn the_report_carries_the_input_summary() {
    for (name, m) in common::families() {
        let t = check(name, &m, &Options::default());
        let r = verify(&m, &t);
        assert_eq!(r.input, Some(vtile::summarize(&m).unwrap()), "{name}");
    }
}

/// `tile_verified` (one connectivity for the tiler and the verifier) gives
/// the tiling `tile` gives and the report `verify` gives, on every family.
#[test]
fn tile_verified_is_tile_then_verify() {
    for (name, m) in common::families() {
        let opts = Options::default().with_seed(3);
        let (t, r) = vtile::tile_verified(&m, &opts, &mut |_, _| {}).unwrap();
        let alone = vtile::tile(&m, &opts).unwrap();
        assert!(common::same_output(&t, &alone), "{name}");
        let v = verify(&m, &alone);
        assert!(r.is_ok() && v.is_ok(), "{name}: {r} / {v}");
        assert_eq!(
            (r.tiles, r.cuts, r.input),
            (v.tiles, v.cuts, v.input),
            "{name}"
        );
    }
}

/// `tile_verified` reports progress that never goes back, says it is
/// verifying, and ends with "done" once the report is made.
#[test]
fn tile_verified_reports_verifying_then_done() {
    let m = vtile_shapes::torus(32, 12, 1.0, 0.4);
    let mut seen: Vec<(f32, String)> = Vec::new();
    let (_, r) = vtile::tile_verified(&m, &Options::default(), &mut |f, s| {
        seen.push((f, s.to_string()))
    })
    .unwrap();
    assert!(r.is_ok(), "{r}");
    assert!(seen.windows(2).all(|w| w[0].0 <= w[1].0), "{seen:?}");
    let last = seen.len() - 1;
    assert_eq!(seen[last], (1.0, "done".to_string()), "{seen:?}");
    assert_eq!(seen[last - 1].1, "verifying", "{seen:?}");
    assert_eq!(seen.iter().filter(|(_, s)| s == "done").count(), 1);
}
