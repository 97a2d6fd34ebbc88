//! The face-based method of Eck et al.: its results pass the same verifier,
//! and it fails where the paper says it does, cleanly.
mod common;
use common::{check, random_mesh, Rng};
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
