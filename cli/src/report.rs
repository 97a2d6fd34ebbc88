//! `report.json`, written by hand: a flat, stable set of fields.

use std::fmt::Write;
use vtile::{Options, Report, RunStats, Summary, Tiling, TriMesh};

pub struct Inputs<'a> {
    pub name: &'a str,
    pub mesh: &'a TriMesh,
    pub summary: &'a Summary,
    pub polygons_split: usize,
    pub format: &'a str,
    pub options: &'a Options,
    /// `--f32`: coordinates rounded to `f32` before tiling.
    pub f32: bool,
    /// What the user should know: how the file was read, fewer tiles than
    /// `--tiles` asked for.
    pub warnings: &'a [String],
    pub tiling: &'a Tiling,
    pub verdict: &'a Report,
    /// The remesh (`--remesh-level J`, J > 0), with its checker's verdict.
    pub remesh: Option<&'a vtile::param::Remesh>,
    pub ms_read: f64,
    pub ms_verify: f64,
    pub ms_write: f64,
}

fn esc(s: &str) -> String {
    let mut o = String::with_capacity(s.len() + 2);
    o.push('"');
    for c in s.chars() {
        match c {
            '"' => o.push_str("\\\""),
            '\\' => o.push_str("\\\\"),
            c if (c as u32) < 0x20 => {
                let _ = write!(o, "\\u{:04x}", c as u32);
            }
            c => o.push(c),
        }
    }
    o.push('"');
    o
}

/// The `remesh` object: its level, size and measures (distances relative to
/// the input's bounding-box diagonal).
fn remesh_json(r: &vtile::param::Remesh) -> String {
    let m = &r.measures;
    format!(
        r#"{{ "level": {}, "vertices": {}, "triangles": {}, "flipped": {}, "hausdorff": {:e}, "rms": {:e}, "l2_stretch": {}, "min_angle_below_10": {}, "milliseconds": {:.3} }}"#,
        r.level,
        r.mesh.positions.len(),
        r.mesh.triangles.len(),
        m.flipped,
        m.hausdorff,
        m.rms,
        m.l2_stretch,
        m.min_angle_below_10,
        m.milliseconds
    )
}

/// The report: one object, its fields in a fixed order.
pub fn json(i: &Inputs) -> String {
    let t = i.tiling;
    let s = &t.stats;
    format!(
        r#"{{
  "vtile_version": {ver},
  "input": {input},
  "options": {options},
  "warnings": [{warn}],
  "tiles": {tiles},
  "triangles_per_tile": {sizes},
  "restarts": {restarts},
  "seeds_added": {seeds},
  "condition_5_violations": {c5},
  "base_mesh": {base},
  "retriangulated": {retri},
  "verification": {verification},
  "remesh": {remesh},
  "milliseconds": {ms}
}}
"#,
        ver = esc(vtile::VERSION),
        input = input_json(i),
        options = options_json(i.options, i.f32),
        warn = strings(i.warnings),
        tiles = s.tiles,
        sizes = tile_sizes_json(t),
        restarts = s.restarts,
        seeds = seeds_json(s),
        c5 = s.cut_ratio_violations,
        base = mesh_size_json(&t.base),
        retri = mesh_size_json(&t.retriangulated),
        verification = verification_json(i.verdict),
        remesh = i.remesh.map_or_else(|| "null".to_string(), remesh_json),
        ms = milliseconds_json(i),
    )
}

/// `"a", "b"`: the items of a JSON list of strings.
fn strings(items: &[String]) -> String {
    items.iter().map(|w| esc(w)).collect::<Vec<_>>().join(", ")
}

/// The `input` object: the file and the mesh as read.
fn input_json(i: &Inputs) -> String {
    let m = i.summary;
    format!(
        r#"{{
    "name": {name},
    "format": {fmt},
    "vertices": {nv},
    "triangles": {nf},
    "referenced_vertices": {rv},
    "unreferenced_vertices": {uv},
    "edges": {ne},
    "components": {nc},
    "boundary_loops": {nb},
    "euler_characteristic": {chi},
    "orientable": {ori},
    "polygons_split": {ps}
  }}"#,
        name = esc(i.name),
        fmt = esc(i.format),
        nv = i.mesh.positions.len(),
        nf = i.mesh.triangles.len(),
        rv = m.vertices,
        uv = i.tiling.stats.unreferenced_vertices,
        ne = m.edges,
        nc = m.components,
        nb = m.boundary_loops,
        chi = m.euler,
        ori = m.orientable,
        ps = i.polygons_split,
    )
}

/// The `options` object: the options the tiling was made with.
fn options_json(o: &Options, f32: bool) -> String {
    let method = match o.method {
        vtile::Method::VertexBased => "vertex",
        vtile::Method::FaceBased => "face",
    };
    format!(
        r#"{{ "tiles": {}, "seed": {}, "cut_ratio": {}, "method": "{method}", "f32": {f32} }}"#,
        o.target_tiles, o.seed, o.cut_ratio
    )
}

/// The `triangles_per_tile` object: the fewest, the most and the mean
/// number of retriangulated faces per tile.
fn tile_sizes_json(t: &Tiling) -> String {
    let tris: Vec<u32> = t.tile_stats.iter().map(|x| x.triangles).collect();
    // A tiling of a valid mesh has a seed, so a tile, in each component.
    let why = "a tiling has at least one tile";
    let min = tris.iter().min().copied().expect(why);
    let max = tris.iter().max().copied().expect(why);
    let mean = tris.iter().map(|&x| x as f64).sum::<f64>() / tris.len() as f64;
    format!(r#"{{ "min": {min}, "max": {max}, "mean": {mean:.3} }}"#)
}

/// The `seeds_added` object: the seeds each stage of the tiler added.
fn seeds_json(s: &RunStats) -> String {
    format!(
        r#"{{
    "initial": {}, "target": {}, "condition_1_disk": {}, "condition_2_boundary_seed": {}, "condition_3_meeting": {},
    "condition_4_cuts": {}, "simplicial_base_mesh": {}, "condition_5_cut_ratio": {}
  }}"#,
        s.seeds_initial,
        s.seeds_target,
        s.seeds_disk,
        s.seeds_boundary_seed,
        s.seeds_meeting,
        s.seeds_cuts,
        s.seeds_simplicial,
        s.seeds_cut_ratio,
    )
}

/// `{ "vertices": V, "triangles": T }`.
fn mesh_size_json(m: &TriMesh) -> String {
    format!(
        r#"{{ "vertices": {}, "triangles": {} }}"#,
        m.positions.len(),
        m.triangles.len()
    )
}

/// The `verification` object: the verifier's verdict.
fn verification_json(r: &Report) -> String {
    format!(
        r#"{{ "ok": {}, "cuts": {}, "failures": [{}] }}"#,
        r.is_ok(),
        r.cuts,
        strings(&r.failures)
    )
}

/// The `milliseconds` object: the time of each stage.
fn milliseconds_json(i: &Inputs) -> String {
    let s = &i.tiling.stats;
    format!(
        r#"{{
    "read": {:.3}, "connectivity": {:.3}, "tiling": {:.3}, "base_mesh": {:.3},
    "retriangulate": {:.3}, "verify": {:.3}, "write": {:.3}
  }}"#,
        i.ms_read,
        s.ms_connectivity,
        s.ms_tiling,
        s.ms_base_mesh,
        s.ms_retriangulate,
        i.ms_verify,
        i.ms_write,
    )
}
