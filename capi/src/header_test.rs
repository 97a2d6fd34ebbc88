//! The committed C header, `include/vtile.h`, is what cbindgen makes of
//! `capi/src/lib.rs` with `capi/cbindgen.toml`, and its version macros match
//! Cargo.toml.
//!
//! `VTILE_BLESS=1 cargo test -p vtile-capi header` rewrites the header.

use std::path::{Path, PathBuf};

const BLESS: &str = "VTILE_BLESS=1 cargo test -p vtile-capi header";

/// The capi crate's folder.
fn crate_dir() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The repository root, where `include/` is.
fn root() -> &'static Path {
    crate_dir()
        .parent()
        .expect("capi/ lies in the repository root")
}

fn header_path() -> PathBuf {
    root().join("include").join("vtile.h")
}

/// The header as cbindgen generates it now.
fn generate() -> String {
    let config = cbindgen::Config::from_file(crate_dir().join("cbindgen.toml"))
        .unwrap_or_else(|e| panic!("cbindgen.toml: {e}"));
    let bindings = cbindgen::Builder::new()
        .with_config(config)
        .with_src(crate_dir().join("src").join("lib.rs"))
        .generate()
        .unwrap_or_else(|e| panic!("cbindgen failed on capi/src/lib.rs: {e}"));
    let mut out = Vec::new();
    bindings.write(&mut out);
    String::from_utf8(out).expect("cbindgen wrote UTF-8")
}

fn first_difference(a: &str, b: &str) -> String {
    let (mut la, mut lb) = (a.lines(), b.lines());
    for n in 1.. {
        match (la.next(), lb.next()) {
            (None, None) => return "(only line endings differ)".into(),
            (x, y) if x != y => {
                return format!(
                    "first difference at line {n}:\n  committed: {}\n  generated: {}",
                    x.unwrap_or("(end of file)"),
                    y.unwrap_or("(end of file)")
                )
            }
            _ => {}
        }
    }
    unreachable!()
}

#[test]
fn header_is_up_to_date() {
    let generated = generate();
    let path = header_path();
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    if committed == generated {
        return;
    }
    if std::env::var_os("VTILE_BLESS").is_some_and(|v| v == "1") {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, &generated)
            .unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
        eprintln!("rewrote {}", path.display());
        return;
    }
    panic!(
        "include/vtile.h is stale: run `{BLESS}`\n{}",
        first_difference(&committed, &generated)
    );
}

fn define(header: &str, name: &str) -> u64 {
    let prefix = format!("#define {name} ");
    let line = header
        .lines()
        .find(|l| l.starts_with(&prefix))
        .unwrap_or_else(|| panic!("include/vtile.h has no `#define {name}`"));
    line[prefix.len()..]
        .trim()
        .parse()
        .unwrap_or_else(|e| panic!("`{line}`: {e}"))
}

#[test]
fn version_macros_match_cargo_toml() {
    let cargo: Vec<u64> = [
        env!("CARGO_PKG_VERSION_MAJOR"),
        env!("CARGO_PKG_VERSION_MINOR"),
        env!("CARGO_PKG_VERSION_PATCH"),
    ]
    .iter()
    .map(|s| s.parse().unwrap())
    .collect();
    let rust: Vec<u64> = [
        crate::VT_VERSION_MAJOR,
        crate::VT_VERSION_MINOR,
        crate::VT_VERSION_PATCH,
    ]
    .iter()
    .map(|&v| v as u64)
    .collect();
    assert_eq!(
        rust,
        cargo,
        "VT_VERSION_* in capi/src/lib.rs differ from Cargo.toml's version {}: update them, then run `{BLESS}`",
        env!("CARGO_PKG_VERSION")
    );
    // The header as generated now (the committed one is compared with it above).
    let header = generate();
    let macros: Vec<u64> = ["VT_VERSION_MAJOR", "VT_VERSION_MINOR", "VT_VERSION_PATCH"]
        .iter()
        .map(|m| define(&header, m))
        .collect();
    assert_eq!(macros, cargo, "version macros in the generated header");
    // `vt_version()` itself is checked in capi/src/lib.rs's unit tests.
}

#[test]
fn header_is_guarded_and_usable_from_cxx() {
    let header = generate();
    assert!(header.contains("#ifndef VTILE_H\n#define VTILE_H"));
    assert!(
        header.contains("extern \"C\""),
        "cpp_compat adds extern \"C\""
    );
    for name in ["vt_tile", "vt_tile_f64", "vt_result_free", "vt_last_error"] {
        assert!(
            header.contains(&format!("{name}(")),
            "the header declares {name}"
        );
    }
}
