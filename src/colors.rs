//! Tile colours for display: adjacent tiles get different colours.
//!
//! Every layer (CLI, C API, C++ adapter, MeshLab plugin) takes its colours
//! from here, so a tiling looks the same wherever it is shown.

use crate::tiling::Tiling;

/// The colour of vertices and faces in no tile (unreferenced vertices, faces
/// split between tiles): a neutral grey that no tile colour uses.
pub const NO_TILE_COLOR: [u8; 3] = [128, 128, 128];

/// A palette of well-separated colours.
const PALETTE: [[u8; 3]; 12] = [
    [230, 25, 75],
    [60, 180, 75],
    [255, 225, 25],
    [0, 130, 200],
    [245, 130, 48],
    [145, 30, 180],
    [70, 240, 240],
    [240, 50, 230],
    [210, 245, 60],
    [250, 190, 212],
    [0, 128, 128],
    [170, 110, 40],
];

/// One colour per tile, by tile id: greedy colouring of the tile adjacency
/// graph (tiles meeting at a vertex of the retriangulated mesh are adjacent)
/// over [`PALETTE`]; beyond it, further colours are derived from the index.
pub fn tile_colors(tiling: &Tiling) -> Vec<[u8; 3]> {
    let n = tiling.tile_count();
    let r = &tiling.retriangulated;
    let mut at: Vec<(u32, u32)> = Vec::with_capacity(3 * r.triangles.len());
    for (t, tri) in r.triangles.iter().zip(&tiling.retriangulated_face_tile) {
        for &v in t {
            at.push((v, tri.0));
        }
    }
    at.sort_unstable();
    at.dedup();
    let mut adj: Vec<(u32, u32)> = Vec::new();
    for group in at.chunk_by(|a, b| a.0 == b.0) {
        for a in group {
            for b in group {
                if a.1 != b.1 {
                    adj.push((a.1, b.1));
                }
            }
        }
    }
    adj.sort_unstable();
    adj.dedup();
    let mut color = vec![usize::MAX; n];
    let mut used = Vec::new();
    let mut k = 0;
    for t in 0..n {
        used.clear();
        while k < adj.len() && adj[k].0 < t as u32 {
            k += 1;
        }
        let mut j = k;
        while j < adj.len() && adj[j].0 == t as u32 {
            used.push(color[adj[j].1 as usize]);
            j += 1;
        }
        color[t] = (0..).find(|c| !used.contains(c)).unwrap_or(0);
    }
    color.into_iter().map(color_of).collect()
}

fn color_of(i: usize) -> [u8; 3] {
    if i < PALETTE.len() {
        return PALETTE[i];
    }
    // Golden-ratio hue steps, bright and saturated.
    let h = (i as f64 * 0.618_033_988_75).fract() * 6.0;
    let x = (1.0 - (h % 2.0 - 1.0).abs()) * 200.0 + 40.0;
    let (hi, lo) = (240.0, 40.0);
    let rgb = match h as u32 {
        0 => [hi, x, lo],
        1 => [x, hi, lo],
        2 => [lo, hi, x],
        3 => [lo, x, hi],
        4 => [x, lo, hi],
        _ => [hi, lo, x],
    };
    rgb.map(|c| c as u8)
}
