//! The mesh generators of `vtile::shapes`: each builds a manifold with the
//! expected topology.

use crate::connectivity::Connectivity;
use crate::shapes;
use crate::TriMesh;
use std::collections::{HashMap, VecDeque};

/// What a mesh is, topologically.
#[derive(Debug, PartialEq, Eq)]
struct Topology {
    euler: i64,
    loops: usize,
    components: usize,
}

fn build(mesh: &TriMesh) -> Connectivity {
    assert!(mesh.positions.iter().all(|p| p.is_finite()));
    Connectivity::build(mesh.vertex_count(), &mesh.triangles)
        .unwrap_or_else(|e| panic!("not a manifold: {e}"))
}

fn topology(mesh: &TriMesh) -> Topology {
    let c = build(mesh);
    let referenced = (0..mesh.vertex_count())
        .filter(|&v| !c.is_unreferenced(crate::VertexId::from(v)))
        .count();
    assert_eq!(referenced, mesh.vertex_count(), "unreferenced vertices");
    Topology {
        euler: referenced as i64 - c.edge_count() as i64 + c.face_count() as i64,
        loops: c.boundary_loops().len(),
        components: c.component_count(),
    }
}

fn expect(mesh: &TriMesh, euler: i64, loops: usize) {
    assert_eq!(
        topology(mesh),
        Topology {
            euler,
            loops,
            components: 1
        }
    );
}

/// Whether the faces can be oriented consistently; if `as_given`, whether
/// they already are (every interior edge traversed once each way).
fn orientable(mesh: &TriMesh, as_given: bool) -> bool {
    let mut edge_faces: HashMap<(u32, u32), Vec<usize>> = HashMap::new();
    for (f, t) in mesh.triangles.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            edge_faces.entry((a.min(b), a.max(b))).or_default().push(f);
        }
    }
    // Whether face f traverses a -> b (true) or b -> a (false).
    let forward = |f: usize, a: u32, b: u32| {
        let t = mesh.triangles[f];
        (0..3).any(|k| t[k] == a && t[(k + 1) % 3] == b)
    };
    // flip[f]: whether f is reversed in the orientation being built.
    let mut flip: Vec<Option<bool>> = vec![None; mesh.triangles.len()];
    for start in 0..mesh.triangles.len() {
        if flip[start].is_some() {
            continue;
        }
        flip[start] = Some(false);
        let mut queue = VecDeque::from([start]);
        while let Some(f) = queue.pop_front() {
            let t = mesh.triangles[f];
            let ff = flip[f].unwrap();
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                for &g in &edge_faces[&(a.min(b), a.max(b))] {
                    if g == f {
                        continue;
                    }
                    // After the flips, f runs a -> b iff !ff; consistent iff
                    // g then runs b -> a, i.e. runs a -> b iff ff.
                    let g_flip = forward(g, a, b) != ff;
                    match flip[g] {
                        None => {
                            if as_given && g_flip {
                                return false;
                            }
                            flip[g] = Some(g_flip);
                            queue.push_back(g);
                        }
                        Some(x) if x != g_flip => return false,
                        Some(_) => {}
                    }
                }
            }
        }
    }
    true
}

/// Six times the signed volume enclosed (positive for outward orientation).
fn signed_volume6(mesh: &TriMesh) -> f64 {
    mesh.triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
            a.dot(b.cross(c))
        })
        .sum()
}

/// Sum of the `z` components of the face normals (positive when facing +z).
fn normal_z(mesh: &TriMesh) -> Vec<f64> {
    mesh.triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| mesh.positions[i as usize]);
            (b - a).cross(c - a).z
        })
        .collect()
}

#[test]
fn icosphere() {
    for s in 0..4 {
        let m = shapes::icosphere(s);
        assert_eq!(m.triangle_count(), 20 * 4usize.pow(s));
        expect(&m, 2, 0);
        assert!(orientable(&m, true));
        assert!(signed_volume6(&m) > 0.0);
        assert!(m.positions.iter().all(|p| (p.length() - 1.0).abs() < 1e-12));
    }
}

#[test]
fn uv_sphere() {
    for (r, s) in [(2, 3), (3, 4), (8, 16), (20, 40)] {
        let m = shapes::uv_sphere(r, s);
        expect(&m, 2, 0);
        assert!(orientable(&m, true));
        assert!(signed_volume6(&m) > 0.0);
        let c = build(&m);
        let last = crate::VertexId::from(m.vertex_count() - 1);
        assert_eq!(c.ring(crate::VertexId(0)).len(), s as usize);
        assert_eq!(c.ring(last).len(), s as usize);
    }
}

#[test]
fn torus() {
    for (a, b) in [(3, 3), (4, 3), (24, 12), (40, 7)] {
        let m = shapes::torus(a, b, 1.0, 0.4);
        assert_eq!(m.triangle_count(), 2 * a as usize * b as usize);
        expect(&m, 0, 0);
        assert!(orientable(&m, true));
        assert!(signed_volume6(&m) > 0.0);
    }
}

#[test]
fn genus() {
    for g in 0..=6 {
        for res in [1, 2, 3] {
            let m = shapes::genus(g, res);
            assert_eq!(
                m.triangle_count(),
                2 * (res * res) as usize * (18 * g as usize + 14)
            );
            expect(&m, 2 - 2 * g as i64, 0);
            assert!(orientable(&m, true));
            assert!(signed_volume6(&m) > 0.0);
            // Not flat: extent in every direction.
            let (lo, hi) = m.positions.iter().fold(
                (glam::DVec3::splat(f64::MAX), glam::DVec3::splat(f64::MIN)),
                |(lo, hi), p| (lo.min(*p), hi.max(*p)),
            );
            assert!((hi - lo).min_element() > 0.5, "{lo} {hi}");
        }
    }
}

#[test]
fn disc_and_annulus() {
    for (r, s) in [(1, 3), (1, 12), (3, 5), (10, 64)] {
        let m = shapes::disc(r, s);
        expect(&m, 1, 1);
        assert!(orientable(&m, true));
        assert!(normal_z(&m).iter().all(|&z| z > 0.0));
        let c = build(&m);
        assert_eq!(c.boundary_loops()[0].len(), s as usize);

        let m = shapes::annulus(r, s, 0.3, 1.0);
        expect(&m, 0, 2);
        assert!(orientable(&m, true));
        assert!(normal_z(&m).iter().all(|&z| z > 0.0));
    }
    // Swapped and degenerate radii still give an annulus.
    expect(&shapes::annulus(2, 8, 2.0, 1.0), 0, 2);
    expect(&shapes::annulus(2, 8, 0.0, 1.0), 0, 2);
}

#[test]
fn grids() {
    expect(&shapes::grid_with_holes(1, 1, &[]), 1, 1);
    expect(&shapes::grid_with_holes(5, 3, &[]), 1, 1);
    let holes = [(1, 1), (3, 1), (5, 1), (1, 3), (4, 4)];
    for h in 0..=holes.len() {
        let m = shapes::grid_with_holes(7, 6, &holes[..h]);
        expect(&m, 1 - h as i64, h + 1);
        assert!(orientable(&m, true));
        assert!(normal_z(&m).iter().all(|&z| z > 0.0));
    }
    // Diagonally touching holes make a bow tie.
    let bad = shapes::grid_with_holes(5, 5, &[(1, 1), (2, 2)]);
    assert!(Connectivity::build(bad.vertex_count(), &bad.triangles).is_err());
    // A 2 × 2 block is one hole; its centre vertex is dropped.
    let block = shapes::grid_with_holes(6, 6, &[(2, 2), (3, 2), (2, 3), (3, 3)]);
    expect(&block, 0, 2);
    assert_eq!(block.vertex_count(), 49 - 1);

    for n in 0..=10 {
        let m = shapes::disc_with_holes(n);
        expect(&m, 1 - n as i64, n as usize + 1);
    }
}

#[test]
fn cylinder_and_strip() {
    for (s, r) in [(3, 1), (8, 1), (16, 10)] {
        let m = shapes::cylinder(s, r);
        expect(&m, 0, 2);
        assert!(orientable(&m, true));
    }
    for (l, w) in [(1, 1), (50, 2), (200, 1), (3, 40)] {
        let m = shapes::strip(l, w);
        assert_eq!(m.triangle_count(), 2 * l as usize * w as usize);
        expect(&m, 1, 1);
    }
}

#[test]
fn moebius() {
    for (s, w) in [(3, 1), (4, 1), (5, 2), (40, 4), (41, 5)] {
        let m = shapes::moebius(s, w);
        expect(&m, 0, 1);
        assert!(!orientable(&m, false), "moebius({s}, {w}) is orientable");
        let c = build(&m);
        assert_eq!(c.boundary_loops()[0].len(), 2 * s as usize);
    }
}

#[test]
fn klein_bottle() {
    for (u, v) in [(3, 3), (3, 4), (4, 4), (5, 7), (40, 16), (41, 17)] {
        let m = shapes::klein_bottle(u, v);
        expect(&m, 0, 0);
        assert!(
            !orientable(&m, false),
            "klein_bottle({u}, {v}) is orientable"
        );
        // No two vertices coincide in space.
        let mut p: Vec<[f64; 3]> = m.positions.iter().map(|p| p.to_array()).collect();
        p.sort_by(|a, b| a.partial_cmp(b).unwrap());
        assert!(p
            .windows(2)
            .all(|w| glam::DVec3::from(w[0]).distance(w[1].into()) > 1e-9));
    }
}

#[test]
fn orientability_check_sees_orientable_surfaces() {
    // The checker itself: a sphere with one face reversed is orientable but
    // not consistently oriented as given.
    let mut m = shapes::icosphere(1);
    m.triangles[7].swap(0, 1);
    assert!(orientable(&m, false));
    assert!(!orientable(&m, true));
}

#[test]
fn small_meshes() {
    let t = shapes::single_triangle();
    expect(&t, 1, 1);
    let t = shapes::tetrahedron();
    expect(&t, 2, 0);
    assert!(orientable(&t, true));
    assert!(signed_volume6(&t) > 0.0);
}

#[test]
fn eck_failure() {
    let m = shapes::eck_failure();
    expect(&m, 2, 0);
    assert!(orientable(&m, true));
    assert!(signed_volume6(&m) > 0.0);
    let c = build(&m);
    let max_valence = (0..m.vertex_count())
        .map(|v| c.ring(crate::VertexId::from(v)).len())
        .max()
        .unwrap();
    assert!(max_valence >= 12);
    assert_eq!(c.ring(crate::VertexId(0)).len(), 16);
    assert_eq!((m.vertex_count(), m.triangle_count()), (40, 76));
}

#[test]
fn jitter() {
    let m = shapes::torus(24, 12, 1.0, 0.4);
    let a = shapes::jitter(&m, 0.2, 7);
    let b = shapes::jitter(&m, 0.2, 7);
    let c = shapes::jitter(&m, 0.2, 8);
    assert_eq!(a, b);
    assert_ne!(a, c);
    assert_eq!(a.triangles, m.triangles);
    let mut edges: Vec<(u32, u32)> = m
        .triangles
        .iter()
        .flat_map(|t| (0..3).map(move |k| (t[k].min(t[(k + 1) % 3]), t[k].max(t[(k + 1) % 3]))))
        .collect();
    edges.sort_unstable();
    edges.dedup();
    let mean = edges
        .iter()
        .map(|&(x, y)| m.positions[x as usize].distance(m.positions[y as usize]))
        .sum::<f64>()
        / edges.len() as f64;
    let moves: Vec<f64> = m
        .positions
        .iter()
        .zip(&a.positions)
        .map(|(p, q)| p.distance(*q))
        .collect();
    assert!(moves.iter().all(|&d| d <= 0.2 * mean * (1.0 + 1e-12)));
    assert!(moves.iter().all(|&d| d > 0.0));
    assert_eq!(shapes::jitter(&m, 0.0, 3), m);
}

#[test]
fn demo() {
    let m = shapes::demo();
    let g = shapes::DEMO_GENUS as i64;
    let b = shapes::DEMO_BOUNDARY_LOOPS as usize;
    assert!(g >= 2 && b >= 1);
    expect(&m, 2 - 2 * g - b as i64, b);
    assert!(orientable(&m, true));
    assert!((15_000..25_000).contains(&m.triangle_count()));
    assert_eq!(m.triangle_count(), 19_488);
}

#[test]
fn deterministic() {
    assert_eq!(shapes::genus(2, 3), shapes::genus(2, 3));
    assert_eq!(shapes::demo(), shapes::demo());
    assert_eq!(shapes::icosphere(3), shapes::icosphere(3));
}
