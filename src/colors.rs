//! Tile colours for display: adjacent tiles get different colours.
//!
//! Every layer (CLI, C API, C++ adapter, MeshLab plugin) takes its colours
//! from here, so a tiling looks the same wherever it is shown.

use crate::ids::TileId;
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
/// over a fixed palette; beyond it, further colours are derived from the index.
pub fn tile_colors(tiling: &Tiling) -> Vec<[u8; 3]> {
    let adjacent = tile_adjacency(tiling);
    greedy_colors(tiling.tile_count(), &adjacent)
        .into_iter()
        .map(color_of)
        .collect()
}

/// A tile at a vertex of the retriangulated mesh.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
struct TileAt {
    vertex: u32,
    tile: TileId,
}

/// Two different tiles that meet at a vertex.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Debug)]
struct Adjacent {
    tile: TileId,
    other: TileId,
}

/// Every pair of adjacent tiles, both ways, sorted and once each.
fn tile_adjacency(tiling: &Tiling) -> Vec<Adjacent> {
    let r = &tiling.retriangulated;
    let faces = || r.triangles.iter().zip(&tiling.retriangulated_face_tile);
    // Only the vertices where faces of two tiles meet make pairs, and they
    // are few (those on the borders): found first, so that only their
    // corners are sorted, not every corner of the mesh.
    let nv = r
        .triangles
        .iter()
        .flatten()
        .max()
        .map_or(0, |&v| v as usize + 1);
    let mut first: Vec<Option<TileId>> = vec![None; nv];
    let mut mixed = vec![false; nv];
    for (tri, &tile) in faces() {
        for &v in tri {
            match first[v as usize] {
                None => first[v as usize] = Some(tile),
                Some(t) if t != tile => mixed[v as usize] = true,
                Some(_) => {}
            }
        }
    }
    let mut at: Vec<TileAt> = Vec::new();
    for (tri, &tile) in faces() {
        for &vertex in tri.iter().filter(|&&v| mixed[v as usize]) {
            at.push(TileAt { vertex, tile });
        }
    }
    pairs_at_vertices(at)
}

/// The pairs of different tiles among `at` at each vertex, both ways,
/// sorted and once each.
fn pairs_at_vertices(mut at: Vec<TileAt>) -> Vec<Adjacent> {
    at.sort_unstable();
    at.dedup();
    let mut adjacent: Vec<Adjacent> = Vec::new();
    for group in at.chunk_by(|a, b| a.vertex == b.vertex) {
        for a in group {
            for b in group {
                if a.tile != b.tile {
                    adjacent.push(Adjacent {
                        tile: a.tile,
                        other: b.tile,
                    });
                }
            }
        }
    }
    adjacent.sort_unstable();
    adjacent.dedup();
    adjacent
}

/// Per tile, in tile order, the smallest colour index that none of its
/// neighbours coloured before it has; `adjacent` sorted by tile.
fn greedy_colors(tiles: usize, adjacent: &[Adjacent]) -> Vec<usize> {
    let mut color = vec![usize::MAX; tiles];
    let mut used = Vec::new();
    let mut k = 0;
    for t in 0..tiles {
        used.clear();
        while k < adjacent.len() && adjacent[k].tile.idx() < t {
            k += 1;
        }
        let mut j = k;
        while j < adjacent.len() && adjacent[j].tile.idx() == t {
            used.push(color[adjacent[j].other.idx()]);
            j += 1;
        }
        color[t] = (0..)
            .find(|c| !used.contains(c))
            .expect("a tile has finitely many neighbours: some colour is free");
    }
    color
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes;

    /// The pairs as first written: from every corner of the mesh.
    fn adjacency_of_all_corners(tiling: &Tiling) -> Vec<Adjacent> {
        let r = &tiling.retriangulated;
        let mut at: Vec<TileAt> = Vec::new();
        for (tri, &tile) in r.triangles.iter().zip(&tiling.retriangulated_face_tile) {
            for &vertex in tri {
                at.push(TileAt { vertex, tile });
            }
        }
        pairs_at_vertices(at)
    }

    /// The pairs found from the border vertices alone are those of every
    /// corner, and tiles meeting at a vertex get different colours.
    #[test]
    fn adjacency_and_colours() {
        let mut several = shapes::torus(12, 8, 1.0, 0.3);
        several.append(&shapes::disc(3, 12));
        let meshes = [
            shapes::icosphere(3),
            shapes::genus(2, 2),
            shapes::strip(40, 2),
            shapes::moebius(30, 3),
            shapes::triangle_soup(30, 1),
            several,
        ];
        for (i, m) in meshes.iter().enumerate() {
            for method in [crate::Method::VertexBased, crate::Method::FaceBased] {
                let o = crate::Options::default().with_method(method);
                // The face-based method refuses some meshes (condition (3)).
                let t = match crate::tile(m, &o) {
                    Ok(t) => t,
                    Err(e) if method == crate::Method::FaceBased => {
                        assert!(matches!(e, crate::Error::MethodFailed(_)), "{e:?}");
                        continue;
                    }
                    Err(e) => panic!("mesh {i}: {e:?}"),
                };
                let adjacent = tile_adjacency(&t);
                assert_eq!(
                    adjacent,
                    adjacency_of_all_corners(&t),
                    "mesh {i}, {method:?}"
                );
                let colors = tile_colors(&t);
                assert_eq!(colors.len(), t.tile_count());
                for a in &adjacent {
                    assert_ne!(colors[a.tile.idx()], colors[a.other.idx()], "mesh {i}");
                }
            }
        }
    }
}
