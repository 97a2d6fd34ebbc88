//! The face-based method of Eck et al.: its results pass the same verifier,
//! and it fails where the paper says it does, cleanly.
mod common;
use common::{check, families, random_mesh, Rng};
use vtile::{tile, Error, Method, Options, TileId};
use vtile_shapes as shapes;

fn face(seed: u64) -> Options {
    Options::default()
        .with_method(Method::FaceBased)
        .with_seed(seed)
}

#[test]
fn face_based_results_verify() {
    for (name, m) in [
        ("tetrahedron", shapes::tetrahedron()),
        ("disc(4,16)", shapes::disc(4, 16)),
        ("torus(48,24)", shapes::torus(48, 24, 1.0, 0.4)),
        ("icosphere(3)", shapes::icosphere(3)),
        ("klein_bottle(40,20)", shapes::klein_bottle(40, 20)),
    ] {
        let t = check(name, &m, &face(1));
        assert_eq!(t.method, Method::FaceBased);
        assert_eq!(
            t.retriangulated, m,
            "{name}: the retriangulated mesh is the input"
        );
        assert!(t.vertex_tile.iter().all(|t| !t.is_valid()), "{name}");
        assert!(
            t.face_tile.iter().all(|x| x.idx() < t.tile_count()),
            "{name}"
        );
        assert_eq!(t.seeds.faces().len(), t.tile_count());
    }
}

/// On random meshes the face-based method either gives a verified tiling or
/// stops with `MethodFailed`: never another error, never a broken result.
#[test]
fn face_based_verifies_or_fails_cleanly() {
    let mut rng = Rng::new(6);
    let (mut ok, mut failed) = (0, 0);
    for case in 0..200 {
        let (name, m) = random_mesh(&mut rng);
        let o = face(rng.next())
            .with_target_tiles(rng.range(0, 12))
            .with_cut_ratio([0.0, 0.1][rng.below(2) as usize]);
        match tile(&m, &o) {
            Ok(t) => {
                let r = vtile::verify(&m, &t);
                assert!(r.is_ok(), "case {case}: {name}: {r}");
                ok += 1;
            }
            Err(Error::MethodFailed(msg)) => {
                assert!(msg.contains("face-based"), "{msg}");
                failed += 1;
            }
            Err(e) => panic!("case {case}: {name}: {e}"),
        }
    }
    // Small random meshes are hard for faces (strips, small grids): about
    // half fail, as the paper's analysis predicts; the rest must verify.
    assert!(ok > 60, "{ok} verified, {failed} failed");
}

/// The paper's failure case of Eck et al.'s method: condition (3) fails at a
/// vertex all of whose faces are seeds already. A strip one triangle wide has
/// such vertices on its boundary; the vertex-based method tiles it.
#[test]
fn the_papers_failure_case() {
    let strip = shapes::strip(40, 1);
    for seed in 0..5 {
        match tile(&strip, &face(seed)) {
            Err(Error::MethodFailed(msg)) => {
                assert!(
                    msg.contains("condition (3)") && msg.contains("are seeds already"),
                    "{msg}"
                );
            }
            other => panic!(
                "seed {seed}: expected the face-based failure, got {:?}",
                other.map(|t| t.tile_count())
            ),
        }
        check(
            "strip, vertex-based",
            &strip,
            &Options::default().with_seed(seed),
        );
    }
}

#[test]
fn face_tiles_of_the_vertex_method_are_whole_faces_only() {
    let m = shapes::torus(24, 12, 1.0, 0.4);
    let t = check("torus", &m, &Options::default());
    for (f, tri) in m.triangles.iter().enumerate() {
        let l = tri.map(|v| t.vertex_tile[v as usize]);
        let want = if l[0] == l[1] && l[1] == l[2] {
            l[0]
        } else {
            TileId::INVALID
        };
        assert_eq!(t.face_tile[f], want);
    }
}

/// The same failure at an interior vertex, as in the paper: on an icosahedron
/// (every vertex interior, valence 5) the face-based method can end with all
/// five faces of a vertex seeds and five tiles meeting there; the
/// vertex-based method tiles it for every seed.
#[test]
fn the_papers_failure_case_at_an_interior_vertex() {
    let ico = shapes::icosphere(0);
    let failures: Vec<u64> = (0..20)
        .filter(|&s| matches!(tile(&ico, &face(s)), Err(Error::MethodFailed(m)) if m.contains("condition (3)")))
        .collect();
    assert!(
        !failures.is_empty(),
        "the face-based method never failed on the icosahedron"
    );
    for seed in 0..20 {
        check(
            "icosahedron, vertex-based",
            &ico,
            &Options::default().with_seed(seed),
        );
    }
}

/// FNV-1a over the outputs that define a face-based tiling: the seed faces
/// in order, every face's and vertex's tile, the base triangles and their
/// vertices, the tiles' statistics and the run's counters.
fn face_fingerprint(t: &vtile::Tiling) -> u64 {
    let mut h = common::Fnv::new();
    let mut eat = |x: u64| h.eat(x);
    for s in t.seeds.faces() {
        eat(s.0 as u64);
    }
    for l in t.face_tile.iter().chain(&t.vertex_tile) {
        eat(l.0 as u64);
    }
    for tri in &t.base.triangles {
        tri.iter().for_each(|&x| eat(x as u64));
    }
    if let vtile::TriplePoints::AtVertices(vs) = &t.triple_points {
        vs.iter().for_each(|v| eat(v.0 as u64));
    }
    for s in &t.tile_stats {
        for x in [s.vertices, s.triangles, s.cuts, s.neighbours] {
            eat(x as u64);
        }
        eat(s.perimeter.to_bits());
    }
    let s = &t.stats;
    for x in [
        s.tiles,
        s.restarts,
        s.seeds_initial,
        s.seeds_target,
        s.seeds_disk,
        s.seeds_boundary_seed,
        s.seeds_meeting,
        s.seeds_cuts,
        s.seeds_simplicial,
        s.seeds_cut_ratio,
        s.cut_ratio_violations,
    ] {
        eat(x as u64);
    }
    h.0
}

/// The cases: every family of `families()` and seeded random meshes, each
/// with three option sets.
fn face_fingerprint_cases() -> Vec<(String, vtile::TriMesh, Options)> {
    let mut meshes: Vec<(String, vtile::TriMesh)> = families()
        .into_iter()
        .map(|(n, m)| (n.to_string(), m))
        .collect();
    let mut rng = Rng::new(88);
    for _ in 0..40 {
        meshes.push(random_mesh(&mut rng));
    }
    let mut out = Vec::new();
    for (i, (name, m)) in meshes.into_iter().enumerate() {
        for (seed, target_tiles, cut_ratio) in
            [(0u64, 0u32, 0.1), (i as u64 + 5, 0, 0.0), (3, 25, 0.2)]
        {
            out.push((
                format!("{name} seed {seed} tiles {target_tiles} ratio {cut_ratio}"),
                m.clone(),
                face(seed)
                    .with_target_tiles(target_tiles)
                    .with_cut_ratio(cut_ratio),
            ));
        }
    }
    out
}

/// The face-based tilings (or failure messages) of `face_fingerprint_cases()`
/// as the implementation before the refactor of issue 11 gave them.
const FACE_FINGERPRINTS: &str = include_str!("data/face_fingerprints.txt");

#[test]
fn face_based_tilings_are_unchanged() {
    let cases = face_fingerprint_cases();
    let got: Vec<String> = cases
        .iter()
        .map(|(name, m, o)| match tile(m, o) {
            Ok(t) => {
                let r = vtile::verify(m, &t);
                assert!(r.is_ok(), "{name}: {r}");
                format!("FP {:#018x} {name}", face_fingerprint(&t))
            }
            Err(e) => format!("ERR {name}: {e}"),
        })
        .collect();
    // VTILE_RECORD=1 writes the list anew (only when the change is meant).
    if std::env::var_os("VTILE_RECORD").is_some() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/data/face_fingerprints.txt"
        );
        std::fs::write(path, got.join("\n") + "\n").expect("write the fingerprints");
        return;
    }
    let want: Vec<&str> = FACE_FINGERPRINTS.lines().collect();
    assert_eq!(want.len(), got.len(), "fingerprint list out of date");
    for (got, want) in got.iter().zip(want) {
        assert_eq!(got, want, "the face-based tiling changed");
    }
}
