//! Measures of a parametrization and its remesh: flipped parameter
//! triangles, distances both ways, L2 stretch, small angles, time.

use super::Remesh;
use crate::mesh::TriMesh;
use glam::{DVec2, DVec3};

/// What [`super::remesh`] measured.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Measures {
    /// Refined triangles whose parameter triangle has zero area or the wrong
    /// orientation in its base triangle's chart (must be 0).
    pub flipped: usize,
    /// Tiles whose mean-value solve folded in rounding and were solved again
    /// with uniform weights.
    pub uniform_fallbacks: usize,
    /// Base triangles whose mean-value re-solve ([`super::RemeshOptions::smooth`])
    /// folded in rounding and kept the sector maps.
    pub region_fallbacks: usize,
    /// Interior base edges whose two regions, solved again as one
    /// ([`super::RemeshOptions::smooth`]), kept their map: no lower
    /// stretch, or a fold in rounding.
    pub diamonds_kept: usize,
    /// Remesh points found outside every parameter triangle by more than
    /// 1e-6 (must be 0; they are clamped onto the nearest).
    pub location_misses: usize,
    /// Largest distance from a sample of the remesh to the input, relative
    /// to the input's bounding-box diagonal.
    pub max_remesh_to_input: f64,
    /// Area-weighted RMS of the same.
    pub rms_remesh_to_input: f64,
    /// Largest distance from a sample of the input to the remesh, relative
    /// to the bounding-box diagonal.
    pub max_input_to_remesh: f64,
    /// Area-weighted RMS of the same.
    pub rms_input_to_remesh: f64,
    /// The larger of the two maxima (the sampled Hausdorff distance).
    pub hausdorff: f64,
    /// The larger of the two RMS distances.
    pub rms: f64,
    /// L2 stretch (Sander et al. 2001) of the map from the base mesh, each
    /// base triangle an equilateral triangle of the same size, to the
    /// surface, normalised so that 1 is an isometry up to scale.
    pub l2_stretch: f64,
    /// Share (0..1) of remesh triangles with a smallest angle below 10°.
    pub min_angle_below_10: f64,
    /// Samples taken on each mesh's triangles (per triangle).
    pub samples_per_triangle: usize,
    /// Milliseconds spent parametrizing.
    pub ms_parametrize: f64,
    /// Milliseconds spent sampling the remesh.
    pub ms_remesh: f64,
    /// Milliseconds spent measuring.
    pub ms_measure: f64,
    /// Milliseconds in all.
    pub milliseconds: f64,
}

/// Barycentric sample points: the level-3 lattice of a triangle (10 points).
fn pattern() -> Vec<[f64; 3]> {
    let mut p = Vec::new();
    for k in 0..=3 {
        for i in 0..=(3 - k) {
            let (a, b) = (i as f64 / 3.0, k as f64 / 3.0);
            p.push([1.0 - a - b, a, b]);
        }
    }
    p
}

/// Closest point on triangle (a, b, c) to p (Ericson, Real-Time Collision Detection 5.1.5).
fn closest_on_triangle(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> DVec3 {
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(ap);
    let d2 = ac.dot(ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let d3 = ab.dot(bp);
    let d4 = ac.dot(bp);
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return a + ab * v;
    }
    let cp = p - c;
    let d5 = ab.dot(cp);
    let d6 = ac.dot(cp);
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return a + ac * w;
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return b + (c - b) * w;
    }
    let denom = 1.0 / (va + vb + vc);
    let v = vb * denom;
    let w = vc * denom;
    let q = a + ab * v + ac * w;
    if q.is_finite() {
        q
    } else {
        // Degenerate triangle: the nearest of its edges' closest points.
        let seg = |x: DVec3, y: DVec3| {
            let d = y - x;
            let t = ((p - x).dot(d) / d.length_squared()).clamp(0.0, 1.0);
            if t.is_finite() {
                x + d * t
            } else {
                x
            }
        };
        [seg(a, b), seg(b, c), seg(c, a)]
            .into_iter()
            .min_by(|x, y| {
                (*x - p)
                    .length_squared()
                    .total_cmp(&(*y - p).length_squared())
            })
            .expect("a triangle has three sides")
    }
}

/// Distance from a point to the triangle `t` of `m`.
pub fn point_triangle_distance(m: &TriMesh, t: usize, p: DVec3) -> f64 {
    let [a, b, c] = m.triangles[t].map(|v| m.positions[v as usize]);
    (closest_on_triangle(p, a, b, c) - p).length()
}

/// A bounding-volume hierarchy over a mesh's triangles, for nearest-point queries.
pub struct Bvh<'a> {
    mesh: &'a TriMesh,
    nodes: Vec<Node>,
    order: Vec<u32>,
}

struct Node {
    lo: DVec3,
    hi: DVec3,
    /// Leaf: range in `order`; inner: children (left, right) with `count == 0`.
    start: u32,
    count: u32,
    right: u32,
}

impl<'a> Bvh<'a> {
    /// Builds the hierarchy (median splits on the longest axis).
    pub fn new(mesh: &'a TriMesh) -> Bvh<'a> {
        let n = mesh.triangles.len();
        let cent: Vec<DVec3> = mesh
            .triangles
            .iter()
            .map(|t| t.iter().map(|&v| mesh.positions[v as usize]).sum::<DVec3>() / 3.0)
            .collect();
        let mut order: Vec<u32> = (0..n as u32).collect();
        let mut nodes = Vec::with_capacity(2 * n / 4 + 1);
        let mut bvh = Bvh {
            mesh,
            nodes: Vec::new(),
            order: Vec::new(),
        };
        if n > 0 {
            Self::build(mesh, &cent, &mut order, 0, n, &mut nodes);
        }
        bvh.nodes = nodes;
        bvh.order = order;
        bvh
    }

    fn bounds(mesh: &TriMesh, order: &[u32]) -> (DVec3, DVec3) {
        let mut lo = DVec3::splat(f64::INFINITY);
        let mut hi = DVec3::splat(f64::NEG_INFINITY);
        for &t in order {
            for &v in &mesh.triangles[t as usize] {
                let p = mesh.positions[v as usize];
                lo = lo.min(p);
                hi = hi.max(p);
            }
        }
        (lo, hi)
    }

    fn build(
        mesh: &TriMesh,
        cent: &[DVec3],
        order: &mut [u32],
        start: usize,
        end: usize,
        nodes: &mut Vec<Node>,
    ) -> u32 {
        let (lo, hi) = Self::bounds(mesh, &order[start..end]);
        let id = nodes.len() as u32;
        nodes.push(Node {
            lo,
            hi,
            start: start as u32,
            count: (end - start) as u32,
            right: 0,
        });
        if end - start <= 4 {
            return id;
        }
        let ext = hi - lo;
        let axis = if ext.x >= ext.y && ext.x >= ext.z {
            0
        } else if ext.y >= ext.z {
            1
        } else {
            2
        };
        let mid = (start + end) / 2;
        order[start..end].select_nth_unstable_by(mid - start, |a, b| {
            cent[*a as usize][axis].total_cmp(&cent[*b as usize][axis])
        });
        let l = Self::build(mesh, cent, order, start, mid, nodes);
        let r = Self::build(mesh, cent, order, mid, end, nodes);
        nodes[id as usize].start = l;
        nodes[id as usize].count = 0;
        nodes[id as usize].right = r;
        id
    }

    /// Distance from `p` to the nearest triangle (infinity for an empty mesh).
    pub fn distance(&self, p: DVec3) -> f64 {
        let mut best = f64::INFINITY;
        if self.nodes.is_empty() {
            return best;
        }
        let box_d2 = |n: &Node| {
            let d = (n.lo - p).max(p - n.hi).max(DVec3::ZERO);
            d.length_squared()
        };
        let mut stack = vec![0u32];
        while let Some(i) = stack.pop() {
            let n = &self.nodes[i as usize];
            if box_d2(n) >= best * best {
                continue;
            }
            if n.count > 0 {
                for &t in &self.order[n.start as usize..(n.start + n.count) as usize] {
                    best = best.min(point_triangle_distance(self.mesh, t as usize, p));
                }
            } else {
                // Children: left = start, right = next node after the left subtree.
                let l = n.start;
                let r = n.right;
                let (dl, dr) = (
                    box_d2(&self.nodes[l as usize]),
                    box_d2(&self.nodes[r as usize]),
                );
                if dl < dr {
                    stack.push(r);
                    stack.push(l);
                } else {
                    stack.push(l);
                    stack.push(r);
                }
            }
        }
        best
    }
}

/// The squared L2 stretch (Sander et al. 2001) of the affine map from
/// parameter triangle `q` onto surface triangle `p`, and the parameter
/// triangle's signed area; `None` for a flat or non-finite parameter triangle.
pub(crate) fn stretch_squared(p: [DVec3; 3], q: [DVec2; 3]) -> Option<(f64, f64)> {
    let area = 0.5 * (q[1] - q[0]).perp_dot(q[2] - q[0]);
    if area.abs() <= 0.0 || !area.is_finite() {
        return None;
    }
    let ss = (p[0] * (q[1].y - q[2].y) + p[1] * (q[2].y - q[0].y) + p[2] * (q[0].y - q[1].y))
        / (2.0 * area);
    let st = (p[0] * (q[2].x - q[1].x) + p[1] * (q[0].x - q[2].x) + p[2] * (q[1].x - q[0].x))
        / (2.0 * area);
    Some((0.5 * (ss.length_squared() + st.length_squared()), area))
}

/// Distances (maximum, area-weighted RMS) from `from` to `to` and back,
/// sampled on faces as [`Measures`] does, relative to the bounding-box
/// diagonal of `to`: ((max, rms) from → to, (max, rms) to → from). For
/// comparing any remesh (another tool's) with its input.
pub fn mesh_distances(from: &TriMesh, to: &TriMesh) -> ((f64, f64), (f64, f64)) {
    let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    for t in &to.triangles {
        for &v in t {
            lo = lo.min(to.positions[v as usize]);
            hi = hi.max(to.positions[v as usize]);
        }
    }
    let d = (hi - lo).length();
    let d = if d > 0.0 { d } else { 1.0 };
    let (a, b) = (Bvh::new(from), Bvh::new(to));
    let (m1, r1) = sampled_distance(from, &b);
    let (m2, r2) = sampled_distance(to, &a);
    ((m1 / d, r1 / d), (m2 / d, r2 / d))
}

/// Distances (max, area-weighted RMS) from samples of `from` to `to`.
fn sampled_distance(from: &TriMesh, to: &Bvh) -> (f64, f64) {
    let pat = pattern();
    let (mut max, mut sum, mut area) = (0.0f64, 0.0f64, 0.0f64);
    for t in &from.triangles {
        let [a, b, c] = t.map(|v| from.positions[v as usize]);
        let ar = 0.5 * (b - a).cross(c - a).length();
        let w = ar / pat.len() as f64;
        for q in &pat {
            let p = a * q[0] + b * q[1] + c * q[2];
            let d = to.distance(p);
            max = max.max(d);
            sum += w * d * d;
        }
        area += ar;
    }
    (max, if area > 0.0 { (sum / area).sqrt() } else { 0.0 })
}

/// Smallest angle of a triangle, in degrees (0 for a degenerate one).
pub fn min_angle_deg(a: DVec3, b: DVec3, c: DVec3) -> f64 {
    let ang = |p: DVec3, q: DVec3, r: DVec3| {
        let (u, v) = (q - p, r - p);
        let d = u.length() * v.length();
        if d > 0.0 {
            (u.dot(v) / d).clamp(-1.0, 1.0).acos().to_degrees()
        } else {
            0.0
        }
    };
    ang(a, b, c).min(ang(b, c, a)).min(ang(c, a, b))
}

/// Fills the distance, stretch and angle measures of `r`.
pub(crate) fn measure(mesh: &TriMesh, _base: &TriMesh, r: &mut Remesh) {
    let m = &mut r.measures;
    let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    for t in &mesh.triangles {
        for &v in t {
            lo = lo.min(mesh.positions[v as usize]);
            hi = hi.max(mesh.positions[v as usize]);
        }
    }
    let diag = (hi - lo).length();
    let diag = if diag > 0.0 { diag } else { 1.0 };
    let bvh_in = Bvh::new(mesh);
    let bvh_re = Bvh::new(&r.mesh);
    let (mx, rms) = sampled_distance(&r.mesh, &bvh_in);
    m.max_remesh_to_input = mx / diag;
    m.rms_remesh_to_input = rms / diag;
    let (mx, rms) = sampled_distance(mesh, &bvh_re);
    m.max_input_to_remesh = mx / diag;
    m.rms_input_to_remesh = rms / diag;
    m.hausdorff = m.max_remesh_to_input.max(m.max_input_to_remesh);
    m.rms = m.rms_remesh_to_input.max(m.rms_input_to_remesh);
    m.samples_per_triangle = pattern().len();

    // L2 stretch over the refined triangles, base triangles equilateral.
    let to2 = |u: f64, v: f64| DVec2::new(u + 0.5 * v, v * 0.75f64.sqrt());
    let (mut num, mut a3, mut a2) = (0.0, 0.0, 0.0);
    for (t, tri) in r.refined.triangles.iter().enumerate() {
        let f = r.refined_face_base[t];
        let bp = tri.map(|v| r.refined_vertex_base[v as usize]);
        let w: Option<Vec<[f64; 3]>> = bp
            .iter()
            .map(|p| {
                super::chart::express(
                    _base,
                    super::Bp {
                        face: p.face,
                        w: [1.0 - p.u - p.v, p.u, p.v],
                    },
                    f,
                )
            })
            .collect();
        let Some(w) = w else { continue };
        let q: Vec<DVec2> = w.iter().map(|w| to2(w[1], w[2])).collect();
        let p = tri.map(|v| r.refined.positions[v as usize]);
        let q = [q[0], q[1], q[2]];
        let Some((l2sq, area)) = stretch_squared(p, q) else {
            continue;
        };
        let ar3 = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).length();
        num += l2sq * ar3;
        a3 += ar3;
        a2 += area.abs();
    }
    m.l2_stretch = if a3 > 0.0 {
        (num / a3).sqrt() * (a2 / a3).sqrt()
    } else {
        0.0
    };

    let small = r
        .mesh
        .triangles
        .iter()
        .filter(|t| {
            let [a, b, c] = t.map(|v| r.mesh.positions[v as usize]);
            min_angle_deg(a, b, c) < 10.0
        })
        .count();
    m.min_angle_below_10 = small as f64 / r.mesh.triangles.len().max(1) as f64;
}
