//! The remesh on the real meshes of `../shared/meshes`, when that folder is
//! there: every valid mesh tiles, remeshes at levels 1–3 and passes the
//! independent checker, with 0 flipped parameter triangles.
//!
//! The files are read by the command line's readers.
#[path = "../../tests/common/mod.rs"]
mod common;
use common::{shared_meshes as shared, VALID_SHARED_MESHES as VALID};
use std::path::Path;
use vtile::param::{self, RemeshOptions};
use vtile::{Options, TriMesh};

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

/// vtile's measures at levels 2-4 and cut ratios 0, 0.1, 0.2, as a markdown
/// table for docs/remesh.md:
/// `cargo test --release -p vtile-cli --test remesh_shared_meshes -- --ignored --nocapture`.
#[test]
#[ignore]
fn remesh_table() {
    let Some(dir) = shared() else { return };
    println!("| mesh | cut ratio | tiles | level | triangles | RMS % | Hausdorff % | L2 stretch | min angle < 10° | ms |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for name in VALID {
        let mesh = read(&dir.join(name));
        for cut_ratio in [0.0, 0.1, 0.2] {
            let t = vtile::tile(&mesh, &Options::default().with_cut_ratio(cut_ratio)).unwrap();
            for level in 2..=4 {
                let r =
                    param::remesh(&mesh, &t, &RemeshOptions::default().with_level(level)).unwrap();
                assert!(param::check(&mesh, &t, &r).is_ok());
                let m = &r.measures;
                println!(
                    "| {name} | {cut_ratio} | {} | {level} | {} | {:.3} | {:.2} | {:.2} | {:.1} % | {:.0} |",
                    t.tile_count(),
                    r.mesh.triangles.len(),
                    100.0 * m.rms,
                    100.0 * m.hausdorff,
                    m.l2_stretch,
                    100.0 * m.min_angle_below_10,
                    m.milliseconds
                );
            }
        }
    }
}

/// The generated families as files for another tool:
/// `$VT_ISO_DIR/inputs/NAME.ply` (NAME the family's name with every
/// character but letters and digits as `_`), read by [`iso_side_by_side`].
/// `VT_ISO_DIR=... cargo test --release -p vtile-cli --test remesh_shared_meshes write_families -- --ignored`.
#[test]
#[ignore]
fn write_families() {
    let Ok(iso_dir) = std::env::var("VT_ISO_DIR") else {
        eprintln!("skipped: VT_ISO_DIR not set");
        return;
    };
    let inputs = Path::new(&iso_dir).join("inputs");
    std::fs::create_dir_all(&inputs).unwrap_or_else(|e| panic!("{}: {e}", inputs.display()));
    for (name, mesh) in common::families() {
        let path = inputs.join(family_file(name));
        let out = vtile_cli::meshio::PlyOut::new(&mesh.positions, &mesh.triangles);
        vtile_cli::meshio::write_ply(&path, &out, true)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    }
}

/// The file name [`write_families`] gives a generated family.
fn family_file(name: &str) -> String {
    let stem: String = name
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    format!("{stem}.ply")
}

/// Measures another tool's remeshes with vtile's measure, beside vtile's
/// remeshes at the two levels whose triangle counts bracket it: for each
/// `NAME` of the shared meshes or of `$VT_ISO_DIR/inputs` with files
/// `$VT_ISO_DIR/NAME.iso*.ply` (made by
/// `scripts/iso_compare.sh` or `scripts/iso_compare_pymeshlab.py`).
/// `VT_ISO_DIR=... cargo test --release -p vtile-cli --test remesh_shared_meshes iso -- --ignored --nocapture`.
#[test]
#[ignore]
fn iso_side_by_side() {
    let Some(dir) = shared() else { return };
    let Ok(iso_dir) = std::env::var("VT_ISO_DIR") else {
        eprintln!("skipped: VT_ISO_DIR not set");
        return;
    };
    println!("| mesh | tool | triangles | RMS % | RMS % remesh → input, input → remesh | Hausdorff % | min angle < 10° | manifold, topology as input | vtile ms (tiling + remesh) |");
    println!("|---|---|---|---|---|---|---|---|---|");
    let mut iso_files: Vec<(String, std::path::PathBuf)> = std::fs::read_dir(&iso_dir)
        .unwrap_or_else(|e| panic!("{iso_dir}: {e}"))
        .filter_map(|e| {
            let path = e.ok()?.path();
            let file = path.file_name()?.to_str()?.to_string();
            let (name, rest) = file.split_once(".iso")?;
            rest.ends_with(".ply").then(|| (name.to_string(), path))
        })
        .collect();
    iso_files.sort();
    for (name, iso_path) in &iso_files {
        let name = name.as_str();
        // A shared mesh, or a generated family written by `write_families`.
        let input = if VALID.contains(&name) {
            dir.join(name)
        } else {
            Path::new(&iso_dir).join("inputs").join(name)
        };
        if !input.is_file() {
            continue;
        }
        let mesh = read(&input);
        let iso = read(iso_path);
        let ((m1, r1), (m2, r2)) = param::measure::mesh_distances(&iso, &mesh);
        let small = iso
            .triangles
            .iter()
            .filter(|t| {
                let [a, b, c] = t.map(|v| iso.positions[v as usize]);
                param::measure::min_angle_deg(a, b, c) < 10.0
            })
            .count() as f64
            / iso.triangles.len().max(1) as f64;
        let topo = |m: &TriMesh| {
            vtile::summarize(m)
                .ok()
                .map(|s| (s.euler, s.boundary_loops, s.components, s.orientable))
        };
        let same = match (topo(&iso), topo(&mesh)) {
            (Some(a), Some(b)) => {
                if a == b {
                    "yes".to_string()
                } else {
                    format!(
                        "manifold, topology differs ({} vs {} components, χ {} vs {})",
                        a.2, b.2, a.0, b.0
                    )
                }
            }
            (None, _) => "no (not a manifold mesh)".to_string(),
            _ => "?".to_string(),
        };
        println!(
            "| {name} | Iso-parametrization | {} | {:.4} | {:.4}, {:.4} | {:.2} | {:.1} % | {same} | |",
            iso.triangles.len(),
            100.0 * r1.max(r2),
            100.0 * r1,
            100.0 * r2,
            100.0 * m1.max(m2),
            100.0 * small
        );
        let row = |label: String, r: &param::Remesh, tiling_ms: f64| {
            let m = &r.measures;
            println!(
                "| {name} | {label} | {} | {:.4} | {:.4}, {:.4} | {:.2} | {:.1} % | {} | {:.0} |",
                r.mesh.triangles.len(),
                100.0 * m.rms,
                100.0 * m.rms_remesh_to_input,
                100.0 * m.rms_input_to_remesh,
                100.0 * m.hausdorff,
                100.0 * m.min_angle_below_10,
                if topo(&r.mesh) == topo(&mesh) {
                    "yes"
                } else {
                    "NO"
                },
                tiling_ms + m.milliseconds
            );
        };
        let clock = std::time::Instant::now();
        let t = vtile::tile(&mesh, &Options::default()).unwrap();
        let default_ms = clock.elapsed().as_secs_f64() * 1e3;
        // The two levels whose triangle counts bracket the other tool's.
        let nb = t.base.triangles.len();
        let above = (0..=6u32)
            .find(|&l| nb << (2 * l) >= iso.triangles.len())
            .unwrap_or(6);
        for level in above.saturating_sub(1)..=above {
            let r = param::remesh(&mesh, &t, &RemeshOptions::default().with_level(level))
                .unwrap_or_else(|e| panic!("{name} level {level}: {e}"));
            row(format!("vtile level {level}"), &r, default_ms);
        }
        // The count matched: the most tiles whose level-L remesh has at most
        // Iso's count (F_base = 2 (tiles − χ) on a closed surface; the tiler
        // may add tiles beyond its target, so the target is lowered until
        // it fits), where that is no fewer than the default tiling has.
        let euler = vtile::summarize(&mesh).map_or(2, |s| s.euler);
        for level in 2..=4u32 {
            let per_base = 1usize << (2 * level);
            let mut target = (iso.triangles.len() / per_base) as i64 / 2 + euler;
            let mut matched = None;
            let mut tiling_ms = 0.0;
            for _ in 0..20 {
                if target < t.tile_count() as i64 {
                    break;
                }
                let clock = std::time::Instant::now();
                let t = vtile::tile(&mesh, &Options::default().with_target_tiles(target as u32))
                    .unwrap();
                tiling_ms = clock.elapsed().as_secs_f64() * 1e3;
                let excess =
                    (t.base.triangles.len() * per_base).saturating_sub(iso.triangles.len());
                if excess == 0 {
                    matched = Some(t);
                    break;
                }
                target -= excess.div_ceil(2 * per_base) as i64;
            }
            let Some(t) = matched else { continue };
            let r = param::remesh(&mesh, &t, &RemeshOptions::default().with_level(level))
                .unwrap_or_else(|e| panic!("{name} {} tiles, level {level}: {e}", t.tile_count()));
            row(
                format!("vtile {} tiles, level {level}", t.tile_count()),
                &r,
                tiling_ms,
            );
        }
    }
}
