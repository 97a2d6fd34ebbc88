//! `report.json`, written by hand: a flat, stable set of fields.

use std::fmt::Write;
use vtile::{topology::Summary, verify::Report, Options, Tiling, TriMesh};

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

pub fn json(i: &Inputs) -> String {
    let t = i.tiling;
    let s = &t.stats;
    let tris: Vec<u32> = t.tile_stats.iter().map(|x| x.triangles).collect();
    let (min, max) = (
        tris.iter().min().copied().unwrap_or(0),
        tris.iter().max().copied().unwrap_or(0),
    );
    let mean = if tris.is_empty() {
        0.0
    } else {
        tris.iter().map(|&x| x as f64).sum::<f64>() / tris.len() as f64
    };
    let failures: Vec<String> = i.verdict.failures.iter().map(|f| esc(f)).collect();
    let method = match i.options.method {
        vtile::Method::VertexBased => "vertex",
        vtile::Method::FaceBased => "face",
    };
    format!(
        r#"{{
  "vtile_version": {ver},
  "input": {{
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
  }},
  "options": {{ "tiles": {tt}, "seed": {seed}, "cut_ratio": {cr}, "method": "{method}", "f32": {f32} }},
  "warnings": [{warn}],
  "tiles": {tiles},
  "triangles_per_tile": {{ "min": {min}, "max": {max}, "mean": {mean:.3} }},
  "restarts": {restarts},
  "seeds_added": {{
    "initial": {si}, "target": {st}, "condition_1_disk": {sd}, "condition_2_boundary_seed": {sb}, "condition_3_meeting": {s3},
    "condition_4_cuts": {sc}, "simplicial_base_mesh": {ss}, "condition_5_cut_ratio": {s5}
  }},
  "condition_5_violations": {c5},
  "base_mesh": {{ "vertices": {bv}, "triangles": {bt} }},
  "retriangulated": {{ "vertices": {rtv}, "triangles": {rtt} }},
  "verification": {{ "ok": {vok}, "cuts": {vcuts}, "failures": [{vf}] }},
  "milliseconds": {{
    "read": {mr:.3}, "connectivity": {mc:.3}, "tiling": {mt:.3}, "base_mesh": {mb:.3},
    "retriangulate": {mrt:.3}, "verify": {mv:.3}, "write": {mw:.3}
  }}
}}
"#,
        ver = esc(vtile::VERSION),
        name = esc(i.name),
        fmt = esc(i.format),
        nv = i.mesh.positions.len(),
        nf = i.mesh.triangles.len(),
        rv = i.summary.vertices,
        uv = s.unreferenced_vertices,
        ne = i.summary.edges,
        nc = i.summary.components,
        nb = i.summary.boundary_loops,
        chi = i.summary.euler,
        ori = i.summary.orientable,
        ps = i.polygons_split,
        tt = i.options.target_tiles,
        f32 = i.f32,
        warn = i
            .warnings
            .iter()
            .map(|w| esc(w))
            .collect::<Vec<_>>()
            .join(", "),
        seed = i.options.seed,
        cr = i.options.cut_ratio,
        tiles = s.tiles,
        restarts = s.restarts,
        si = s.seeds_initial,
        st = s.seeds_target,
        sd = s.seeds_disk,
        sb = s.seeds_boundary_seed,
        s3 = s.seeds_meeting,
        sc = s.seeds_cuts,
        ss = s.seeds_simplicial,
        s5 = s.seeds_cut_ratio,
        c5 = s.cut_ratio_violations,
        bv = t.base.positions.len(),
        bt = t.base.triangles.len(),
        rtv = t.retriangulated.positions.len(),
        rtt = t.retriangulated.triangles.len(),
        vok = i.verdict.is_ok(),
        vcuts = i.verdict.cuts,
        vf = failures.join(", "),
        mr = i.ms_read,
        mc = s.ms_connectivity,
        mt = s.ms_tiling,
        mb = s.ms_base_mesh,
        mrt = s.ms_retriangulate,
        mv = i.ms_verify,
        mw = i.ms_write,
    )
}
