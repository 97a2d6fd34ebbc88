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
    /// however many triangles share it): counting sort into rows, then each
    /// row sorted and deduplicated in place. Indices must be in range.
    pub fn new(mesh: &TriMesh) -> Graph {
        let nv = mesh.positions.len();
        let mut off = vec![0u32; nv + 1];
        for tri in &mesh.triangles {
            for &v in tri {
                off[v as usize + 1] += 2;
            }
        }
        for v in 0..nv {
            off[v + 1] += off[v];
        }
        let mut fill = off.clone();
        let mut adj = vec![0u32; off[nv] as usize];
        for tri in &mesh.triangles {
            for k in 0..3 {
                let (a, b) = (tri[k], tri[(k + 1) % 3]);
                adj[fill[a as usize] as usize] = b;
                fill[a as usize] += 1;
                adj[fill[b as usize] as usize] = a;
                fill[b as usize] += 1;
            }
        }
        drop(fill);
        // Sort and deduplicate each row, compacting in place.
        let (mut w, mut start) = (0usize, 0usize);
        for v in 0..nv {
            let end = off[v + 1] as usize;
            adj[start..end].sort_unstable();
            off[v] = w as u32;
            let mut last = u32::MAX;
            for k in start..end {
                if adj[k] != last {
                    last = adj[k];
                    adj[w] = last;
                    w += 1;
                }
            }
            start = end;
        }
        off[nv] = w as u32;
        adj.truncate(w);
        let p = &mesh.positions;
        let lengths = (0..nv)
            .flat_map(|v| {
                let (adj, off) = (&adj, &off);
                (off[v]..off[v + 1]).map(move |k| (p[v] - p[adj[k as usize] as usize]).length())
            })
            .collect();
        Graph {
            offsets: off,
            neighbours: adj,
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
