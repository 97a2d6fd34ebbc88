//! Point location in one base triangle's chart: the refined triangles whose
//! parameters lie in it, bucketed in a uniform grid over the unit (u, v) triangle.

use glam::{DVec2, DVec3};

/// A located point: its position, the input face it lies on, and the refined triangle.
pub(crate) struct Hit {
    pub pos: DVec3,
    pub tri: u32,
    /// Smallest barycentric coordinate before clamping (negative: outside every triangle).
    pub slack: f64,
}

pub(crate) struct Chart {
    tris: Vec<u32>,
    uv: Vec<[DVec2; 3]>,
    cells: usize,
    offsets: Vec<u32>,
    items: Vec<u32>,
}

fn bary(p: DVec2, t: &[DVec2; 3]) -> [f64; 3] {
    let d = (t[1] - t[0]).perp_dot(t[2] - t[0]);
    let l1 = (p - t[0]).perp_dot(t[2] - t[0]) / d;
    let l2 = (t[1] - t[0]).perp_dot(p - t[0]) / d;
    [1.0 - l1 - l2, l1, l2]
}

impl Chart {
    /// `tris`: refined triangle ids; `uv`: their corners' (u, v) in this chart.
    pub fn new(tris: Vec<u32>, uv: Vec<[DVec2; 3]>) -> Chart {
        let n = tris.len().max(1);
        let cells = ((n as f64).sqrt().ceil() as usize).clamp(1, 512);
        let cell_range = |t: &[DVec2; 3]| {
            let lo = t[0].min(t[1]).min(t[2]);
            let hi = t[0].max(t[1]).max(t[2]);
            let f = |x: f64| ((x * cells as f64).floor().max(0.0) as usize).min(cells - 1);
            (f(lo.x), f(hi.x), f(lo.y), f(hi.y))
        };
        let mut count = vec![0u32; cells * cells + 1];
        for t in &uv {
            let (x0, x1, y0, y1) = cell_range(t);
            for y in y0..=y1 {
                for x in x0..=x1 {
                    count[y * cells + x + 1] += 1;
                }
            }
        }
        for i in 1..count.len() {
            count[i] += count[i - 1];
        }
        let mut fill = count.clone();
        let mut items = vec![0u32; *count.last().expect("cells² + 1 prefix sums") as usize];
        for (k, t) in uv.iter().enumerate() {
            let (x0, x1, y0, y1) = cell_range(t);
            for y in y0..=y1 {
                for x in x0..=x1 {
                    let c = y * cells + x;
                    items[fill[c] as usize] = k as u32;
                    fill[c] += 1;
                }
            }
        }
        Chart {
            tris,
            uv,
            cells,
            offsets: count,
            items,
        }
    }

    /// Locates `p` and interpolates the 3D corners `pos` of the refined
    /// triangle holding it (clamped onto it when `p` is a rounding error outside).
    pub fn locate(&self, p: DVec2, corners: impl Fn(u32) -> [DVec3; 3]) -> Option<Hit> {
        let f = |x: f64| ((x * self.cells as f64).floor().max(0.0) as usize).min(self.cells - 1);
        let c = f(p.y) * self.cells + f(p.x);
        let mut best: Option<(f64, usize, [f64; 3])> = None;
        let consider = |k: usize, best: &mut Option<(f64, usize, [f64; 3])>| {
            let b = bary(p, &self.uv[k]);
            let m = b[0].min(b[1]).min(b[2]);
            if m.is_finite() && best.is_none_or(|x| m > x.0) {
                *best = Some((m, k, b));
            }
        };
        for &k in &self.items[self.offsets[c] as usize..self.offsets[c + 1] as usize] {
            consider(k as usize, &mut best);
        }
        if best.is_none_or(|b| b.0 < -1e-9) {
            for k in 0..self.uv.len() {
                consider(k, &mut best);
            }
        }
        let (m, k, b) = best?;
        let b = b.map(|x| x.max(0.0));
        let s = b[0] + b[1] + b[2];
        let b = b.map(|x| x / s);
        let tri = self.tris[k];
        let q = corners(tri);
        Some(Hit {
            pos: q[0] * b[0] + q[1] * b[1] + q[2] * b[2],
            tri,
            slack: m,
        })
    }
}
