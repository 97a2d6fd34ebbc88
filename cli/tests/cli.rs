//! The `vtile` command line: outputs, exit codes, determinism.
#[path = "../../tests/common/mod.rs"]
mod common;
use common::vtile_cli as vtile;

fn tmp(name: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("vtile-cli-{}-{name}", std::process::id()))
}

#[test]
fn demo_writes_all_outputs_and_is_deterministic() {
    let (a, b) = (tmp("a"), tmp("b"));
    for d in [&a, &b] {
        let (code, out, err) = vtile(&["-o", d.to_str().unwrap(), "--seed", "5"]);
        assert_eq!(code, 0, "{err}");
        assert!(out.contains("verified"), "{out}");
    }
    for f in ["tiles.ply", "retriangulated.ply", "base.ply"] {
        let (x, y) = (
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
        );
        assert_eq!(x, y, "{f} differs between two runs with the same seed");
        assert!(
            x.starts_with(b"ply\nformat binary_little_endian 1.0\n"),
            "{f}"
        );
    }
    let header =
        String::from_utf8_lossy(&std::fs::read(a.join("tiles.ply")).unwrap()[..400]).into_owned();
    assert!(
        header.contains("property int tile") && header.contains("property uchar red"),
        "{header}"
    );
    let base =
        String::from_utf8_lossy(&std::fs::read(a.join("base.ply")).unwrap()[..400]).into_owned();
    assert!(base.contains("property int seed"), "{base}");
    let report = std::fs::read_to_string(a.join("report.json")).unwrap();
    for key in [
        "\"tiles\"",
        "\"restarts\"",
        "\"euler_characteristic\": -5",
        "\"boundary_loops\": 1",
        "\"ok\": true",
    ] {
        assert!(report.contains(key), "report.json lacks {key}: {report}");
    }
    let _ = (std::fs::remove_dir_all(a), std::fs::remove_dir_all(b));
}

#[test]
fn ascii_output_and_reading_it_back() {
    let d = tmp("ascii");
    let (code, _, err) = vtile(&[
        "-o",
        d.to_str().unwrap(),
        "--ascii",
        "--quiet",
        "--tiles",
        "30",
    ]);
    assert_eq!(code, 0, "{err}");
    let t = std::fs::read_to_string(d.join("tiles.ply")).unwrap();
    assert!(t.starts_with("ply\nformat ascii 1.0\n"));
    // The written mesh is itself a valid input.
    let e = tmp("again");
    let (code, out, err) = vtile(&[
        d.join("retriangulated.ply").to_str().unwrap(),
        "-o",
        e.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{out}{err}");
    let _ = (std::fs::remove_dir_all(d), std::fs::remove_dir_all(e));
}

#[test]
fn exit_codes() {
    assert_eq!(vtile(&["--tiles"]).0, 2);
    assert_eq!(vtile(&["--tiles", "many"]).0, 2);
    assert_eq!(vtile(&["--cut-ratio", "1.5"]).0, 2);
    assert_eq!(vtile(&["--method", "edge"]).0, 2);
    assert_eq!(vtile(&["--bogus"]).0, 2);
    assert_eq!(vtile(&["--help"]).0, 0);
    let (code, _, err) = vtile(&["/nonexistent/mesh.ply"]);
    assert_eq!(code, 4, "{err}");
    assert!(err.contains("/nonexistent/mesh.ply"), "{err}");
    // A bow tie: invalid mesh, exit 3, the message names the vertex.
    let d = tmp("bad");
    std::fs::create_dir_all(&d).unwrap();
    let off = d.join("bowtie.off");
    std::fs::write(
        &off,
        "OFF\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n-1 0 0\n-1 -1 0\n3 0 1 2\n3 0 3 4\n",
    )
    .unwrap();
    let (code, _, err) = vtile(&[off.to_str().unwrap(), "-o", d.to_str().unwrap()]);
    assert_eq!(code, 3, "{err}");
    assert!(
        err.contains("non-manifold vertex 0") && !err.contains("panicked"),
        "{err}"
    );
    let garbage = d.join("garbage.ply");
    std::fs::write(
        &garbage,
        "ply\nformat ascii 1.0\nelement vertex 2\nproperty floot x\nend_header\n",
    )
    .unwrap();
    let (code, _, err) = vtile(&[garbage.to_str().unwrap(), "-o", d.to_str().unwrap()]);
    assert_eq!(code, 4, "{err}");
    let _ = std::fs::remove_dir_all(d);
}

#[test]
fn face_method_writes_face_tiles_and_fails_cleanly() {
    let d = tmp("face");
    let (code, _, err) = vtile(&[
        "-o",
        d.to_str().unwrap(),
        "--method",
        "face",
        "--ascii",
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    let t = std::fs::read_to_string(d.join("tiles.ply")).unwrap();
    let header = &t[..t.find("end_header").unwrap()];
    assert!(
        header.contains("element face") && header.matches("property int tile").count() == 2,
        "{header}"
    );
    assert!(std::fs::read_to_string(d.join("report.json"))
        .unwrap()
        .contains(r#""method": "face""#));
    // A strip one triangle wide: the face-based method's known failure, exit 5.
    let off = d.join("strip.off");
    let mut s = String::from("OFF\n42 40 0\n");
    for i in 0..21 {
        s += &format!("{i} 0 0\n{i} 1 0\n");
    }
    for i in 0..20 {
        let (a, b, c, e) = (2 * i, 2 * i + 2, 2 * i + 3, 2 * i + 1);
        s += &format!("3 {a} {b} {c}\n3 {a} {c} {e}\n");
    }
    std::fs::write(&off, s).unwrap();
    let (code, _, err) = vtile(&[
        off.to_str().unwrap(),
        "-o",
        d.to_str().unwrap(),
        "--method",
        "face",
    ]);
    assert_eq!(code, 5, "{err}");
    assert!(err.contains("condition (3)"), "{err}");
    let (code, _, err) = vtile(&[off.to_str().unwrap(), "-o", d.to_str().unwrap(), "--quiet"]);
    assert_eq!(code, 0, "{err}");
    let _ = std::fs::remove_dir_all(d);
}

#[test]
fn polygons_split_are_counted_with_the_triangles_they_gave() {
    // A cube of five quads and two triangles in place of the sixth quad.
    let obj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n\
               f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5\nf 5 8 4\n";
    let d = tmp("polygons");
    std::fs::create_dir_all(&d).unwrap();
    let input = d.join("cube.obj");
    std::fs::write(&input, obj).unwrap();
    let (_, _, err) = vtile(&[
        input.to_str().unwrap(),
        "-o",
        d.join("out").to_str().unwrap(),
    ]);
    assert!(
        err.contains("5 polygons with more than 3 corners were split into 10 triangles"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(d);
}
