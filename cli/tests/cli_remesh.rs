//! `vtile --remesh-level J`: remesh.ply and the parametrization columns in
//! tiles.ply, checked from the files alone; bad levels refused clearly.
#[path = "../../tests/common/mod.rs"]
mod common;
use common::vtile_cli as vtile;
use std::path::{Path, PathBuf};
use vtile_cli::meshio::read_mesh;

fn tmp(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("vtile-remesh-{}-{name}", std::process::id()))
}

fn header(path: &Path) -> String {
    let bytes = std::fs::read(path).unwrap();
    let end = bytes
        .windows(11)
        .position(|w| w == b"end_header\n")
        .expect("a PLY header");
    String::from_utf8_lossy(&bytes[..end]).into_owned()
}

/// A generated mesh written as ASCII OFF, so that the test reads it back
/// exactly as the command line does.
fn write_off(path: &Path, m: &vtile::TriMesh) {
    let mut s = format!("OFF\n{} {} 0\n", m.positions.len(), m.triangles.len());
    for p in &m.positions {
        s += &format!("{:?} {:?} {:?}\n", p.x, p.y, p.z);
    }
    for t in &m.triangles {
        s += &format!("3 {} {} {}\n", t[0], t[1], t[2]);
    }
    std::fs::write(path, s).unwrap();
}

#[test]
fn remesh_files_have_the_counts_topology_and_columns() {
    let dir = tmp("ok");
    std::fs::create_dir_all(&dir).unwrap();
    let mut several = vtile_shapes::torus(30, 12, 1.0, 0.35);
    several.append(&vtile_shapes::disc(4, 20));
    several.append(&vtile_shapes::moebius(40, 3));
    for (name, m) in [
        ("genus2", vtile_shapes::genus(2, 2)),
        ("several", several),
        ("klein", vtile_shapes::klein_bottle(30, 16)),
    ] {
        let input = dir.join(format!("{name}.off"));
        write_off(&input, &m);
        let out = dir.join(name);
        for level in [1u32, 2] {
            let (code, stdout, err) = vtile(&[
                input.to_str().unwrap(),
                "-o",
                out.to_str().unwrap(),
                "--remesh-level",
                &level.to_string(),
            ]);
            assert_eq!(code, 0, "{name} level {level}: {err}");
            assert!(
                stdout.contains(&format!("remesh level {level}")),
                "{stdout}"
            );
            let base = read_mesh(&out.join("base.ply")).unwrap().mesh;
            let remesh = read_mesh(&out.join("remesh.ply")).unwrap().mesh;
            assert_eq!(
                remesh.triangles.len(),
                base.triangles.len() << (2 * level),
                "{name} level {level}: F_base * 4^j triangles"
            );
            let (a, b) = (
                vtile::summarize(&m).unwrap(),
                vtile::summarize(&remesh).unwrap(),
            );
            assert_eq!(
                (a.euler, a.boundary_loops, a.components, a.orientable),
                (b.euler, b.boundary_loops, b.components, b.orientable),
                "{name} level {level}: the remesh's topology"
            );
            for f in ["remesh.ply", "tiles.ply"] {
                let h = header(&out.join(f));
                for p in [
                    "property int base_face",
                    "property float base_u",
                    "property float base_v",
                ] {
                    assert!(h.contains(p), "{name}: {f} lacks {p}: {h}");
                }
            }
            let report = std::fs::read_to_string(out.join("report.json")).unwrap();
            for key in [
                format!("\"level\": {level}"),
                format!("\"triangles\": {}", remesh.triangles.len()),
                "\"flipped\": 0".to_string(),
                "\"hausdorff\"".into(),
                "\"rms\"".into(),
                "\"l2_stretch\"".into(),
                "\"min_angle_below_10\"".into(),
            ] {
                assert!(
                    report.contains(&key),
                    "{name}: report.json lacks {key}: {report}"
                );
            }
        }
        // Without --remesh-level, no remesh and no stale remesh.ply.
        let (code, _, err) = vtile(&[input.to_str().unwrap(), "-o", out.to_str().unwrap()]);
        assert_eq!(code, 0, "{err}");
        assert!(!out.join("remesh.ply").exists());
        assert!(!header(&out.join("tiles.ply")).contains("base_face"));
        let report = std::fs::read_to_string(out.join("report.json")).unwrap();
        assert!(report.contains("\"remesh\": null"), "{report}");
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn bad_remesh_levels_are_refused_clearly() {
    let out = tmp("bad");
    let (code, _, err) = vtile(&["-o", out.to_str().unwrap(), "--remesh-level", "20"]);
    assert_eq!(code, 6, "{err}");
    assert!(
        err.contains("--remesh-level 20: remesh level 20 is too large"),
        "{err}"
    );
    assert!(!out.join("report.json").exists() && !out.join("remesh.ply").exists());
    let (code, _, err) = vtile(&["-o", out.to_str().unwrap(), "--remesh-level", "x"]);
    assert_eq!(code, 2, "{err}");
    let (code, _, err) = vtile(&[
        "-o",
        out.to_str().unwrap(),
        "--method",
        "face",
        "--remesh-level",
        "1",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("vertex-based"), "{err}");
    let _ = std::fs::remove_dir_all(out);
}
