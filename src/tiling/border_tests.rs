//! The borders the tiler keeps up to date across restarts (only the cuts
//! through faces whose tiles changed are walked again, and a condition (5)
//! trial is undone from a log) are, at every check, exactly the borders
//! computed from scratch: same cuts in the same order, walked from the same
//! starts, same lengths to the bit, same triple points and boundary arcs;
//! and the checks kept across restarts decide what the checks on those
//! listed borders decide (the same seed for the same reason, the same
//! condition (5) failures in the same order).

use super::{tile, Options, SELF_CHECK};
use crate::shapes;
use crate::verify::verify;

#[test]
fn kept_borders_equal_borders_from_scratch() {
    SELF_CHECK.with(|c| c.set(true));
    let mut several = shapes::torus(20, 8, 1.0, 0.3);
    several.append(&shapes::disc(3, 12));
    several.append(&shapes::moebius(30, 2));
    // Closed parts alike: closed cuts of one length, which stay while the
    // others are repaired, ordered by where their faces are in the border
    // face list (which the other parts' restarts move).
    let mut alike = shapes::icosphere(1);
    for i in 1..12 {
        let mut part = shapes::icosphere(1);
        for p in &mut part.positions {
            p.x += 3.0 * i as f64;
        }
        alike.append(&part);
    }
    let cases = [
        ("icosphere(2)", shapes::icosphere(2)),
        ("torus(40,16)", shapes::torus(40, 16, 1.0, 0.35)),
        ("genus(3,2)", shapes::genus(3, 2)),
        ("disc_with_holes(6)", shapes::disc_with_holes(6)),
        ("annulus(5,30)", shapes::annulus(5, 30, 0.3, 1.0)),
        ("strip(120,1)", shapes::strip(120, 1)),
        ("moebius(50,3)", shapes::moebius(50, 3)),
        ("klein(30,16)", shapes::klein_bottle(30, 16)),
        ("several", several),
        ("12 icospheres(1)", alike),
        (
            "jittered icosphere(3)",
            shapes::jitter(&shapes::icosphere(3), 0.3, 4),
        ),
        ("scan_like(60,20,12,7)", shapes::scan_like(60, 20, 12, 7)),
        ("double_cone(200)", shapes::double_cone(200)),
        ("strip(600,1)", shapes::strip(600, 1)),
        ("scan_like(80,30,20,3)", shapes::scan_like(80, 30, 20, 3)),
        ("triangle_soup(40,2)", shapes::triangle_soup(40, 2)),
        (
            "jittered genus(2,3)",
            shapes::jitter(&shapes::genus(2, 3), 0.25, 7),
        ),
        ("eck_failure", shapes::eck_failure()),
    ];
    // In one thread, and in parts (the border face list of the first growth
    // then kept on a thread of its own).
    for (name, m) in cases {
        for (seed, target_tiles, cut_ratio) in [(1u64, 0u32, 0.1), (9, 30, 0.25), (4, 7, 0.0)] {
            let o = Options::default()
                .with_seed(seed)
                .with_target_tiles(target_tiles)
                .with_cut_ratio(cut_ratio);
            for parts in [1, 2] {
                let t = crate::parallel::with_parts(parts, || tile(&m, &o))
                    .unwrap_or_else(|e| panic!("{name} {o:?} in {parts} parts: {e}"));
                let r = verify(&m, &t);
                assert!(r.is_ok(), "{name} {o:?} in {parts} parts: {r}");
            }
        }
    }
    SELF_CHECK.with(|c| c.set(false));
}

/// The tiler with every split made in parts on threads (the connectivity,
/// the edge lengths, the border face list of the first growth on a thread
/// of its own, the retriangulation) tiles as it does in one thread.
#[test]
fn tilings_in_parts_are_those_of_one_thread() {
    let cases = [
        ("torus(40,16)", shapes::torus(40, 16, 1.0, 0.35)),
        ("scan_like(60,20,12,7)", shapes::scan_like(60, 20, 12, 7)),
        ("moebius(50,3)", shapes::moebius(50, 3)),
        ("eck_failure", shapes::eck_failure()),
    ];
    for (name, m) in cases {
        let o = Options::default().with_seed(5);
        let run = |parts| crate::parallel::with_parts(parts, || tile(&m, &o).unwrap());
        let one = run(1);
        for parts in 2..4 {
            let split = run(parts);
            assert_eq!(
                split.vertex_tile, one.vertex_tile,
                "{name} in {parts} parts"
            );
            assert_eq!(split.seeds, one.seeds, "{name} in {parts} parts");
            assert_eq!(
                split.base.triangles, one.base.triangles,
                "{name} in {parts} parts"
            );
            assert_eq!(
                split.retriangulated, one.retriangulated,
                "{name} in {parts} parts"
            );
            assert_eq!(
                (
                    &split.retriangulated_face_tile,
                    &split.retriangulated_face_source,
                    &split.new_vertex_source
                ),
                (
                    &one.retriangulated_face_tile,
                    &one.retriangulated_face_source,
                    &one.new_vertex_source
                ),
                "{name} in {parts} parts"
            );
        }
    }
}
