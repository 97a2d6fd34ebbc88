//! The real meshes of `../shared/meshes`, when that folder is there, through
//! the `vtile` command line (which verifies every result): the valid ones must
//! tile and verify with and without condition (5); the broken ones must be
//! refused with exit code 3 and the right error.
#[path = "../../tests/common/mod.rs"]
mod common;
use common::{shared_meshes as shared, vtile_cli as vtile, VALID_SHARED_MESHES as VALID};

#[test]
fn valid_shared_meshes_tile_and_verify() {
    let Some(dir) = shared() else { return };
    let out = std::env::temp_dir().join(format!("vtile-shared-{}", std::process::id()));
    for name in VALID {
        for ratio in ["0", "0.1"] {
            let path = dir.join(name);
            let o = out.join(format!("{name}-{ratio}"));
            let (code, _, err) = vtile(&[
                path.to_str().unwrap(),
                "-o",
                o.to_str().unwrap(),
                "--cut-ratio",
                ratio,
                "--quiet",
            ]);
            assert_eq!(code, 0, "{name} (cut ratio {ratio}): {err}");
            let report = std::fs::read_to_string(o.join("report.json")).unwrap();
            assert!(
                report.contains(r#""verification": { "ok": true"#),
                "{name}: {report}"
            );
        }
    }
    let _ = std::fs::remove_dir_all(out);
}

#[test]
fn broken_shared_meshes_are_refused_with_the_right_error() {
    let Some(dir) = shared() else { return };
    let cases = [
        (
            "ajc_beetle_sutherland.obj",
            "non-manifold edge",
            "47 non-manifold edges",
        ),
        (
            "gc_triple_vierbein.obj",
            "non-manifold edge",
            "20 non-manifold edges",
        ),
        (
            "gc_hourglass_ico.obj",
            "non-manifold vertex",
            "1 non-manifold vertex",
        ),
        (
            "ajc_ogre.obj",
            "non-manifold vertex",
            "3 non-manifold vertices",
        ),
    ];
    for (name, what, count) in cases {
        let path = dir.join(name);
        let (code, _, err) = vtile(&[
            path.to_str().unwrap(),
            "-o",
            "/nonexistent/never-written",
            "--quiet",
        ]);
        assert_eq!(code, 3, "{name}: {err}");
        assert!(err.contains(what) && err.contains(count), "{name}: {err}");
    }
}
