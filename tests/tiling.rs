//! The tiler on generated meshes; every result goes through the verifier.
mod common;
use common::{check, env_u64, families, random_mesh, random_options, same_output, Rng};
use vtile::{tile, Error, MeshError, Options, TileId, TriMesh, VertexId};
use vtile_shapes as shapes;

#[test]
fn every_family_verifies_with_and_without_condition_5() {
    for (name, m) in families() {
        for cut_ratio in [0.0, 0.1] {
            let t = check(name, &m, &Options::default().with_cut_ratio(cut_ratio));
            assert!(t.stats.tiles >= 3, "{name}: {} tiles", t.stats.tiles);
        }
    }
}

#[test]
fn random_meshes_seeds_targets_and_jitter() {
    // VTILE_CASES=5000 for a longer run; VTILE_RNG to explore other cases.
    let cases = env_u64("VTILE_CASES", 300);
    let start = env_u64("VTILE_RNG", 20261212);
    let mut rng = Rng::new(start);
    for case in 0..cases {
        let (name, m) = random_mesh(&mut rng);
        let opts = random_options(&mut rng);
        let t = check(&format!("case {case}: {name}"), &m, &opts);
        let referenced = (0..m.positions.len())
            .filter(|&v| t.vertex_tile[v].is_valid())
            .count() as u32;
        assert!(
            t.stats.tiles >= opts.target_tiles.min(referenced),
            "case {case}: {name}: target not reached"
        );
    }
}

#[test]
fn same_seed_same_output_and_other_seeds_differ() {
    let m = shapes::genus(2, 3);
    for seed in [0u64, 1, 77] {
        let o = Options::default().with_seed(seed);
        let a = check("genus", &m, &o);
        let b = check("genus", &m, &o);
        assert!(same_output(&a, &b), "seed {seed}: two runs differ");
    }
    let a = check("genus", &m, &Options::default().with_seed(1));
    let b = check("genus", &m, &Options::default().with_seed(2));
    assert_ne!(
        a.vertex_tile, b.vertex_tile,
        "the seed should matter on a closed surface"
    );
}

/// When every vertex is a seed the base mesh is the input itself.
#[test]
fn every_vertex_a_seed_gives_the_input_as_base_mesh() {
    let meshes = [
        ("tetrahedron", shapes::tetrahedron()),
        ("icosphere(1)", shapes::icosphere(1)),
        ("torus(8,4)", shapes::torus(8, 4, 1.0, 0.4)),
        ("moebius(12,1)", shapes::moebius(12, 1)),
        ("disc(2,6)", shapes::disc(2, 6)),
        ("klein(8,6)", shapes::klein_bottle(8, 6)),
    ];
    for (name, m) in meshes {
        let n = m.positions.len() as u32;
        let t = check(
            name,
            &m,
            &Options::default().with_target_tiles(n).with_cut_ratio(0.0),
        );
        assert_eq!(t.stats.tiles, n, "{name}");
        let mut base: Vec<[u32; 3]> = t
            .base
            .triangles
            .iter()
            .map(|tri| tri.map(|b| t.seeds.vertices()[b as usize].0))
            .collect();
        let mut input = m.triangles.clone();
        base.sort_unstable();
        input.sort_unstable();
        assert_eq!(base, input, "{name}: base mesh is not the input");
        assert_eq!(
            t.retriangulated.triangles.len(),
            6 * m.triangles.len(),
            "{name}"
        );
    }
}

/// The paper's failure case of the face-based method: every face at a
/// high-valence vertex would have to be a seed. Vertex-based tiling copes.
#[test]
fn eck_failure_case_is_tiled() {
    let m = shapes::eck_failure();
    for seed in 0..20 {
        for cut_ratio in [0.0, 0.1] {
            check(
                "eck_failure",
                &m,
                &Options::default().with_seed(seed).with_cut_ratio(cut_ratio),
            );
        }
    }
}

/// A one-vertex tile around a pole of valence 64 cannot meet (5); the run
/// still ends and reports what is left.
#[test]
fn unsatisfiable_condition_5_terminates_and_is_reported() {
    let m = shapes::uv_sphere(6, 64);
    let t = check(
        "uv_sphere(6,64)",
        &m,
        &Options::default().with_cut_ratio(0.3).with_target_tiles(30),
    );
    assert!(t.stats.seeds_cut_ratio <= t.stats.tiles);
}

#[test]
fn unreferenced_vertices_get_no_tile() {
    let mut m = shapes::icosphere(1);
    let n = m.positions.len();
    m.positions.push(glam::DVec3::new(5.0, 5.0, 5.0));
    m.positions.insert(0, glam::DVec3::ZERO);
    for t in &mut m.triangles {
        for i in t.iter_mut() {
            *i += 1;
        }
    }
    let t = check("icosphere with unreferenced", &m, &Options::default());
    assert_eq!(t.vertex_tile[0], TileId::INVALID);
    assert_eq!(t.vertex_tile[n + 1], TileId::INVALID);
    assert_eq!(t.stats.unreferenced_vertices, 2);
    assert_eq!(
        t.retriangulated.positions[..m.positions.len()],
        m.positions[..]
    );
}

#[test]
fn zero_area_triangles_and_coincident_vertices() {
    // A flat grid where one row of vertices is collapsed onto the next: every
    // triangle in between has zero area and zero-length edges.
    let mut m = shapes::grid_with_holes(8, 8, &[]);
    let ys: Vec<f64> = m.positions.iter().map(|p| p.y).collect();
    let y1 = ys.iter().cloned().fold(f64::INFINITY, f64::min);
    let y2 = ys
        .iter()
        .cloned()
        .filter(|&y| y > y1 + 1e-12)
        .fold(f64::INFINITY, f64::min);
    for p in &mut m.positions {
        if (p.y - y2).abs() < 1e-12 {
            p.y = y1;
        }
    }
    check("collapsed grid", &m, &Options::default());
    // All vertices at one point.
    let mut z = shapes::torus(12, 6, 1.0, 0.3);
    z.positions.iter_mut().for_each(|p| *p = glam::DVec3::ONE);
    check("torus at a point", &z, &Options::default());
}

#[test]
fn components_are_tiled_independently() {
    let mut m = shapes::torus(20, 8, 1.0, 0.3);
    m.append(&shapes::icosphere(1));
    m.append(&shapes::annulus(2, 12, 0.3, 1.0));
    let t = check("three components", &m, &Options::default());
    assert_eq!(t.stats.components, 3);
    assert_eq!(t.stats.boundary_loops, 2);
}

fn err(m: &TriMesh) -> MeshError {
    match tile(m, &Options::default()) {
        Err(Error::InvalidMesh(e)) => e,
        other => panic!("expected an invalid mesh error, got {other:?}"),
    }
}

#[test]
fn invalid_meshes_name_the_element_and_count() {
    let tet = shapes::tetrahedron();
    assert_eq!(
        err(&TriMesh::default()),
        MeshError::Empty {
            vertices: 0,
            triangles: 0
        }
    );
    let mut m = tet.clone();
    m.triangles[1][2] = 9;
    m.triangles[3][0] = 10;
    assert!(
        matches!(err(&m), MeshError::IndexOutOfRange { triangle, index: 9, count: 2, .. } if triangle.0 == 1)
    );
    let mut m = tet.clone();
    m.positions[2].x = f64::NAN;
    m.positions[3].z = f64::INFINITY;
    assert_eq!(
        err(&m),
        MeshError::NonFiniteCoordinate {
            vertex: VertexId(2),
            count: 2
        }
    );
    let mut m = tet.clone();
    m.triangles[2] = [1, 1, 2];
    assert!(matches!(err(&m), MeshError::RepeatedIndex { triangle, count: 1 } if triangle.0 == 2));
    let mut m = tet.clone();
    let t0 = m.triangles[0];
    m.triangles.push([t0[2], t0[0], t0[1]]);
    assert!(
        matches!(err(&m), MeshError::DuplicateTriangle { triangle, first, count: 1 } if triangle.0 == 4 && first.0 == 0)
    );
    // Repeated triangles come first whatever else is wrong, in either
    // orientation, alone or three times, in a closed mesh or apart.
    let mut m = tet.clone();
    m.triangles.push([t0[1], t0[0], t0[2]]);
    m.triangles.push(t0);
    assert!(
        matches!(err(&m), MeshError::DuplicateTriangle { triangle, first, count: 2 } if triangle.0 == 4 && first.0 == 0)
    );
    let mut m = tet.clone();
    m.positions.push(glam::DVec3::new(2.0, 2.0, 2.0));
    m.triangles.push([0, 1, 4]); // a third triangle on edge (0, 1)
    m.triangles.push(m.triangles[3]);
    assert!(
        matches!(err(&m), MeshError::DuplicateTriangle { triangle, first, count: 1 } if triangle.0 == 5 && first.0 == 3)
    );
    let two = TriMesh::from_f64(
        &[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        &[[0, 1, 2], [0, 1, 2]],
    );
    assert!(
        matches!(err(&two), MeshError::DuplicateTriangle { triangle, first, count: 1 } if triangle.0 == 1 && first.0 == 0)
    );
    // Three triangles on edge (0, 1).
    let m = TriMesh::from_f64(
        &[
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, -1.0, 0.0],
            [0.0, 0.0, 1.0],
        ],
        &[[0, 1, 2], [1, 0, 3], [0, 1, 4]],
    );
    assert!(
        matches!(err(&m), MeshError::NonManifoldEdge { edge, triangles: 3, count: 1 } if edge == (VertexId(0), VertexId(1)))
    );
    // A bow tie at vertex 0.
    let m = TriMesh::from_f64(
        &[
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [-1.0, 0.0, 0.0],
            [-1.0, -1.0, 0.0],
        ],
        &[[0, 1, 2], [0, 3, 4]],
    );
    assert_eq!(
        err(&m),
        MeshError::NonManifoldVertex {
            vertex: VertexId(0),
            fans: 2,
            count: 1
        }
    );
    let msg = Error::InvalidMesh(err(&m)).to_string();
    assert!(
        msg.contains("vertex 0") && msg.contains("1 non-manifold"),
        "{msg}"
    );
}

#[test]
fn options_out_of_range_are_refused() {
    let m = shapes::tetrahedron();
    for r in [-0.1, 1.0, f64::NAN] {
        assert!(matches!(
            tile(&m, &Options::default().with_cut_ratio(r)),
            Err(Error::InvalidOption(_))
        ));
    }
}

/// Coordinates so large that squared lengths overflow are refused clearly;
/// large and tiny ones that stay finite tile as usual.
#[test]
fn huge_coordinates_are_refused_and_extreme_scales_work() {
    for (scale, ok) in [
        (1e154, false),
        (1e300, false),
        (1e140, true),
        (1e-300, true),
    ] {
        let mut m = shapes::eck_failure();
        m.positions.iter_mut().for_each(|p| *p *= scale);
        match tile(&m, &Options::default()) {
            Ok(_) if ok => {
                check("scaled", &m, &Options::default());
            }
            Err(Error::InvalidMesh(MeshError::NonFiniteCoordinate { count, .. })) if !ok => {
                assert!(count > 0);
            }
            other => panic!("scale {scale}: {:?}", other.map(|t| t.tile_count())),
        }
    }
}

// Shared by tests/tiling.rs: the tilings of the generated families, as
// fingerprints (a hash of the seeds in order, every vertex's tile, the
// restarts and the seeds added per reason).

/// FNV-1a over the outputs that define a tiling.
fn fingerprint(t: &vtile::Tiling) -> u64 {
    let mut h = common::Fnv::new();
    let mut eat = |x: u64| h.eat(x);
    for s in t.seeds.vertices() {
        eat(s.0 as u64);
    }
    for l in &t.vertex_tile {
        eat(l.0 as u64);
    }
    let s = &t.stats;
    for x in [
        s.tiles,
        s.restarts,
        s.seeds_disk,
        s.seeds_boundary_seed,
        s.seeds_cuts,
        s.seeds_simplicial,
        s.seeds_cut_ratio,
        s.cut_ratio_violations,
    ] {
        eat(x as u64);
    }
    h.0
}

/// The cases: every family of `families()`, the benchmark's generators made
/// small, and seeded random meshes, each with a few options.
fn fingerprint_cases() -> Vec<(String, vtile::TriMesh, vtile::Options)> {
    use vtile::Options;
    let mut meshes: Vec<(String, vtile::TriMesh)> = families()
        .into_iter()
        .map(|(n, m)| (n.to_string(), m))
        .collect();
    meshes.push((
        "scan_like(40,12,9,3)".into(),
        shapes::scan_like(40, 12, 9, 3),
    ));
    meshes.push((
        "scan_like(90,30,20,5)".into(),
        shapes::scan_like(90, 30, 20, 5),
    ));
    meshes.push(("double_cone(300)".into(), shapes::double_cone(300)));
    meshes.push(("triangle_soup(50,2)".into(), shapes::triangle_soup(50, 2)));
    meshes.push(("strip(400,1)".into(), shapes::strip(400, 1)));
    let mut rng = common::Rng::new(77);
    for _ in 0..60 {
        meshes.push(common::random_mesh(&mut rng));
    }
    let mut out = Vec::new();
    for (i, (name, m)) in meshes.into_iter().enumerate() {
        for (seed, target_tiles, cut_ratio) in
            [(0u64, 0u32, 0.1), (i as u64 + 5, 0, 0.0), (3, 25, 0.2)]
        {
            out.push((
                format!("{name} seed {seed} tiles {target_tiles} ratio {cut_ratio}"),
                m.clone(),
                Options::default()
                    .with_seed(seed)
                    .with_target_tiles(target_tiles)
                    .with_cut_ratio(cut_ratio),
            ));
        }
    }
    out
}

/// The fingerprints of `fingerprint_cases()` as the implementation before
/// the incremental borders (whole-mesh borders after every restart, trials
/// undone from a clone of the state) gave them: the tiling is unchanged.
const FINGERPRINTS: &str = include_str!("data/fingerprints.txt");

#[test]
fn tilings_are_those_of_the_whole_mesh_implementation() {
    let want: Vec<&str> = FINGERPRINTS.lines().collect();
    let cases = fingerprint_cases();
    assert_eq!(want.len(), cases.len(), "fingerprint list out of date");
    for ((name, m, o), line) in cases.iter().zip(want) {
        let t = check(name, m, o);
        let got = format!("FP {:#018x} {}", fingerprint(&t), name);
        assert_eq!(got, line, "the tiling changed");
    }
}

/// A mesh whose tiling cannot fit in memory is refused before anything is
/// allocated for it (ignored by default: the mesh itself takes 840 MB; the
/// machine must have less than 28 GB of memory and swap).
#[test]
#[ignore]
fn a_mesh_too_large_for_memory_is_refused() {
    let m = TriMesh {
        positions: vec![glam::DVec3::ZERO; 3],
        triangles: vec![[0, 1, 2]; 70_000_000],
    };
    match tile(&m, &Options::default()) {
        Err(Error::TooLarge(msg)) => assert!(msg.contains("too large for memory"), "{msg}"),
        other => panic!("{:?}", other.map(|t| t.tile_count())),
    }
}

/// The benchmark's generators have the topology they claim.
#[test]
fn scan_like_cone_and_soup_generators() {
    let topo = |m: &TriMesh| {
        let s = vtile::summarize(m).unwrap();
        (s.components, s.boundary_loops)
    };
    assert_eq!(topo(&shapes::scan_like(120, 16, 9, 1)), (10, 1 + 16 + 3));
    assert_eq!(topo(&shapes::double_cone(500)), (1, 0));
    assert_eq!(topo(&shapes::triangle_soup(40, 1)), (40, 40));
    let cone = shapes::double_cone(500);
    let pole_valence = cone.triangles.iter().filter(|t| t.contains(&0)).count();
    assert_eq!(pole_valence, 500);
    check(
        "scan_like",
        &shapes::scan_like(120, 16, 9, 1),
        &Options::default(),
    );
    check("double_cone", &cone, &Options::default());
    check("soup", &shapes::triangle_soup(40, 1), &Options::default());
}
