//! The remesh on the real meshes of `../shared/meshes`, when that folder is
//! there: every valid mesh tiles, remeshes at levels 1–3 and passes the
//! independent checker, with 0 flipped parameter triangles.
//!
//! The files are read by the command line's readers.
use std::path::{Path, PathBuf};
use vtile::param::{self, RemeshOptions};
use vtile::{Options, TriMesh};

fn shared() -> Option<PathBuf> {
    let d = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/meshes");
    if d.is_dir() {
        Some(d)
    } else {
        eprintln!(
            "skipped: {} not found (it is only present in vtile's own workspace)",
            d.display()
        );
        None
    }
}

const VALID: &[&str] = &[
    "hoppe_mechpart_coarse.ply",
    "gc_cat_head.obj",
    "gc_moebius_tri.off",
    "libigl_3holes.off",
    "hoppe_mechpart.ply",
    "libigl_fertility.off",
    "ajc_rocker_arm.obj",
    "libigl_beetle.off",
    "stanford_bun_zipper.ply",
    "hoppe_bunny_holefilled.ply",
    "cyberware_horse.ply",
];

/// The mesh in `path`, read as the command line reads it.
fn read(path: &Path) -> TriMesh {
    vtile_cli::meshio::read_mesh(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .mesh
}

#[test]
fn valid_shared_meshes_remesh_at_levels_1_to_3() {
    let Some(dir) = shared() else { return };
    for name in VALID {
        let mesh = read(&dir.join(name));
        let t = vtile::tile(&mesh, &Options::default())
            .unwrap_or_else(|e| panic!("{name}: tiling failed: {e}"));
        for level in 1..=3 {
            let r = param::remesh(
                &mesh,
                &t,
                &RemeshOptions::default()
                    .with_level(level)
                    .with_measure(level == 3),
            )
            .unwrap_or_else(|e| panic!("{name} level {level}: {e}"));
            let rep = param::check(&mesh, &t, &r);
            assert!(rep.is_ok(), "{name} level {level}: {rep}");
            assert_eq!(r.measures.flipped, 0, "{name} level {level}");
            assert_eq!(r.measures.location_misses, 0, "{name} level {level}");
            let m = &r.measures;
            eprintln!(
                "{name}: level {level}: {} tiles, {} triangles, rms {:.3e}, hausdorff {:.3e}, L2 stretch {:.3}, min angle < 10°: {:.1} %, {:.0} ms",
                t.tile_count(),
                r.mesh.triangles.len(),
                m.rms,
                m.hausdorff,
                m.l2_stretch,
                100.0 * m.min_angle_below_10,
                m.milliseconds
            );
        }
    }
}
