//! A plain multi-source Dijkstra over the vertices of a triangle mesh, written
//! apart from the tiler's growth on purpose: it is the benchmarks' yardstick
//! (one bare pass) and the reference the Voronoi oracle test compares the
//! tiles against. Edge weights are Euclidean edge lengths, as in the tiler.

use std::cmp::Reverse;
use std::collections::BinaryHeap;
use vtile::TriMesh;

/// The vertex graph of a mesh in compressed sparse rows: the neighbours of
/// vertex `v` are `neighbours[offsets[v]..offsets[v + 1]]`, with the edge
/// lengths in `lengths` at the same places.
pub struct Graph {
    /// Row starts, one per vertex plus one.
    pub offsets: Vec<u32>,
    /// Neighbour of every row entry.
    pub neighbours: Vec<u32>,
    /// Euclidean length of every row entry's edge.
    pub lengths: Vec<f64>,
}

impl Graph {
    /// Builds the graph from the triangles (each edge once per direction,
    /// however many triangles share it). Indices must be in range.
    pub fn new(mesh: &TriMesh) -> Graph {
        let n = mesh.positions.len();
        let mut pairs: Vec<(u32, u32)> = Vec::with_capacity(6 * mesh.triangles.len());
        for t in &mesh.triangles {
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                pairs.push((a, b));
                pairs.push((b, a));
            }
        }
        pairs.sort_unstable();
        pairs.dedup();
        let mut offsets = vec![0u32; n + 1];
        for &(a, _) in &pairs {
            offsets[a as usize + 1] += 1;
        }
        for v in 0..n {
            offsets[v + 1] += offsets[v];
        }
        let neighbours: Vec<u32> = pairs.iter().map(|&(_, b)| b).collect();
        let lengths = pairs
            .iter()
            .map(|&(a, b)| (mesh.positions[a as usize] - mesh.positions[b as usize]).length())
            .collect();
        Graph {
            offsets,
            neighbours,
            lengths,
        }
    }

    /// Number of vertices.
    pub fn vertex_count(&self) -> usize {
        self.offsets.len() - 1
    }

    /// Distance from every vertex to the nearest of `sources`, walking only
    /// vertices for which `allowed` holds (sources included); infinity where
    /// none is reachable.
    pub fn distances(&self, sources: &[u32], allowed: impl Fn(u32) -> bool) -> Vec<f64> {
        let mut dist = vec![f64::INFINITY; self.vertex_count()];
        let mut heap = BinaryHeap::new();
        for &s in sources {
            if allowed(s) {
                dist[s as usize] = 0.0;
                heap.push(Reverse((0u64, s)));
            }
        }
        while let Some(Reverse((bits, v))) = heap.pop() {
            let d = f64::from_bits(bits);
            if d > dist[v as usize] {
                continue;
            }
            let row = self.offsets[v as usize] as usize..self.offsets[v as usize + 1] as usize;
            for k in row {
                let w = self.neighbours[k];
                let nd = d + self.lengths[k];
                if nd < dist[w as usize] && allowed(w) {
                    dist[w as usize] = nd;
                    // Non-negative distances order like their bit patterns.
                    heap.push(Reverse((nd.to_bits(), w)));
                }
            }
        }
        dist
    }
}
