//! The remesh on the real meshes of `../shared/meshes`, when that folder is
//! there: every valid mesh tiles, remeshes at levels 1–3 and passes the
//! independent checker, with 0 flipped parameter triangles.
//!
//! The files are read by a small reader of its own (OBJ, OFF, PLY through
//! `ply-rs-bw`), so that this test does not depend on the CLI's modules.
use std::path::{Path, PathBuf};
use vtile::param::{self, RemeshOptions};
use vtile::{Options, TriMesh};

fn shared() -> Option<PathBuf> {
    let d = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/meshes");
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

/// Polygons are fanned into triangles.
fn fan(poly: &[u32], tris: &mut Vec<[u32; 3]>) {
    for k in 1..poly.len().saturating_sub(1) {
        tris.push([poly[0], poly[k], poly[k + 1]]);
    }
}

fn read_obj(text: &str) -> TriMesh {
    let (mut p, mut t) = (Vec::new(), Vec::new());
    for line in text.lines() {
        let mut it = line.split_whitespace();
        match it.next() {
            Some("v") => {
                let c: Vec<f64> = it.take(3).map(|x| x.parse().unwrap()).collect();
                p.push([c[0], c[1], c[2]]);
            }
            Some("f") => {
                let n = p.len() as i64;
                let poly: Vec<u32> = it
                    .map(|x| {
                        let i: i64 = x.split('/').next().unwrap().parse().unwrap();
                        (if i < 0 { n + i } else { i - 1 }) as u32
                    })
                    .collect();
                fan(&poly, &mut t);
            }
            _ => {}
        }
    }
    TriMesh::from_f64(&p, &t)
}

fn read_off(text: &str) -> TriMesh {
    let mut toks = text
        .lines()
        .map(|l| l.split('#').next().unwrap_or(""))
        .flat_map(|l| l.split_whitespace());
    let head = toks.next().unwrap();
    let nv: usize = if head == "OFF" {
        toks.next().unwrap().parse().unwrap()
    } else {
        head.trim_start_matches("OFF").parse().unwrap()
    };
    let nf: usize = toks.next().unwrap().parse().unwrap();
    let _ne = toks.next();
    let mut p = Vec::with_capacity(nv);
    for _ in 0..nv {
        let c: Vec<f64> = (0..3)
            .map(|_| toks.next().unwrap().parse().unwrap())
            .collect();
        p.push([c[0], c[1], c[2]]);
    }
    let mut t = Vec::new();
    for _ in 0..nf {
        let k: usize = toks.next().unwrap().parse().unwrap();
        let poly: Vec<u32> = (0..k)
            .map(|_| toks.next().unwrap().parse().unwrap())
            .collect();
        fan(&poly, &mut t);
    }
    TriMesh::from_f64(&p, &t)
}

fn read_ply(path: &Path) -> TriMesh {
    use ply_rs_bw::parser::Parser;
    use ply_rs_bw::ply::{DefaultElement, Property};
    let mut f = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    let ply = Parser::<DefaultElement>::new().read_ply(&mut f).unwrap();
    let num = |p: &Property| -> f64 {
        match *p {
            Property::Float(x) => x as f64,
            Property::Double(x) => x,
            Property::Int(x) => x as f64,
            Property::UInt(x) => x as f64,
            Property::Short(x) => x as f64,
            Property::UShort(x) => x as f64,
            Property::Char(x) => x as f64,
            Property::UChar(x) => x as f64,
            _ => f64::NAN,
        }
    };
    let list = |p: &Property| -> Option<Vec<u32>> {
        Some(match p {
            Property::ListInt(v) => v.iter().map(|&x| x as u32).collect(),
            Property::ListUInt(v) => v.clone(),
            Property::ListShort(v) => v.iter().map(|&x| x as u32).collect(),
            Property::ListUShort(v) => v.iter().map(|&x| x as u32).collect(),
            Property::ListChar(v) => v.iter().map(|&x| x as u32).collect(),
            Property::ListUChar(v) => v.iter().map(|&x| x as u32).collect(),
            _ => return None,
        })
    };
    let p: Vec<[f64; 3]> = ply.payload["vertex"]
        .iter()
        .map(|v| [num(&v["x"]), num(&v["y"]), num(&v["z"])])
        .collect();
    let mut t = Vec::new();
    for f in &ply.payload["face"] {
        let poly = f
            .get("vertex_indices")
            .or_else(|| f.get("vertex_index"))
            .and_then(list)
            .unwrap();
        fan(&poly, &mut t);
    }
    TriMesh::from_f64(&p, &t)
}

fn read(path: &Path) -> TriMesh {
    match path.extension().and_then(|e| e.to_str()) {
        Some("obj") => read_obj(&std::fs::read_to_string(path).unwrap()),
        Some("off") => read_off(&std::fs::read_to_string(path).unwrap()),
        _ => read_ply(path),
    }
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
/// `cargo test --release --test param_shared -- --ignored --nocapture`.
#[test]
#[ignore]
fn remesh_table() {
    let Some(dir) = shared() else { return };
    println!("| mesh | cut ratio | tiles | level | triangles | RMS % | Hausdorff % | L2 stretch | min angle < 10° | ms |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for name in VALID {
        let mesh = read(&dir.join(name));
        for cut_ratio in [0.0, 0.1, 0.2] {
            let t = vtile::tile(
                &mesh,
                &Options {
                    cut_ratio,
                    ..Default::default()
                },
            )
            .unwrap();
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

/// Measures another tool's remeshes with vtile's measure, beside vtile's
/// remesh at the nearest triangle count: for each `NAME` of the shared
/// meshes with a file `$VT_ISO_DIR/NAME.iso.ply` (made by
/// `scripts/iso_compare.sh`).
/// `VT_ISO_DIR=... cargo test --release --test param_shared iso -- --ignored --nocapture`.
#[test]
#[ignore]
fn iso_side_by_side() {
    let Some(dir) = shared() else { return };
    let Ok(iso_dir) = std::env::var("VT_ISO_DIR") else {
        eprintln!("skipped: VT_ISO_DIR not set");
        return;
    };
    println!("| mesh | tool | triangles | RMS % | Hausdorff % | min angle < 10° | manifold, topology as input |");
    println!("|---|---|---|---|---|---|---|");
    for name in VALID {
        let iso_path = Path::new(&iso_dir).join(format!("{name}.iso.ply"));
        if !iso_path.is_file() {
            continue;
        }
        let mesh = read(&dir.join(name));
        let iso = read(&iso_path);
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
            vtile::mesh::validate(m).ok().map(|c| {
                let mut t = vtile::topology::components(&c);
                t.sort_unstable();
                t
            })
        };
        let same = match (topo(&iso), topo(&mesh)) {
            (Some(a), Some(b)) => {
                if a == b {
                    "yes".to_string()
                } else {
                    format!(
                        "manifold, topology differs ({} vs {} components)",
                        a.len(),
                        b.len()
                    )
                }
            }
            (None, _) => "no (not a manifold mesh)".to_string(),
            _ => "?".to_string(),
        };
        println!(
            "| {name} | Iso-parametrization | {} | {:.3} | {:.2} | {:.1} % | {same} |",
            iso.triangles.len(),
            100.0 * r1.max(r2),
            100.0 * m1.max(m2),
            100.0 * small
        );
        let t = vtile::tile(&mesh, &Options::default()).unwrap();
        let nb = t.base.triangles.len() as f64;
        let level = (0..=6u32)
            .min_by(|&a, &b| {
                let d = |l: u32| {
                    ((nb * 4f64.powi(l as i32)).ln() - (iso.triangles.len() as f64).ln()).abs()
                };
                d(a).total_cmp(&d(b))
            })
            .unwrap_or(3);
        let r = param::remesh(&mesh, &t, &RemeshOptions::default().with_level(level)).unwrap();
        let m = &r.measures;
        println!(
            "| {name} | vtile level {level} | {} | {:.3} | {:.2} | {:.1} % | yes |",
            r.mesh.triangles.len(),
            100.0 * m.rms,
            100.0 * m.hausdorff,
            100.0 * m.min_angle_below_10
        );
    }
}
