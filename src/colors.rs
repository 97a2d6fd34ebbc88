//! Tile colours for display: adjacent tiles get different colours.
//!
//! Every layer (CLI, C API, C++ adapter, MeshLab plugin) takes its colours
//! from here, so a tiling looks the same wherever it is shown.

use crate::tiling::Tiling;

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
/// graph (tiles sharing an input triangle are adjacent) over [`PALETTE`];
/// beyond it, further colours are derived from the colour index.
pub fn tile_colors(tiling: &Tiling, triangles: &[[u32; 3]]) -> Vec<[u8; 3]> {
    let n = tiling.tile_seed.len();
    let mut adj: Vec<(u32, u32)> = Vec::new();
    for t in triangles {
        let l = t.map(|v| tiling.vertex_tile[v as usize].0);
        for (a, b) in [(l[0], l[1]), (l[1], l[2]), (l[0], l[2])] {
            if a != b {
                adj.push((a.min(b), a.max(b)));
                adj.push((a.max(b), a.min(b)));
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
