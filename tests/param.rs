//! The parametrization and the remesh on generated meshes: every result goes
//! through the tiling verifier and the remesh checker (`param::check`).
mod common;
use common::{check as tile_checked, env_u64, families, random_mesh, random_options, Rng};
use vtile::param::{self, RemeshError, RemeshOptions};
use vtile::{Options, TriMesh};
use vtile_shapes as shapes;

/// Remeshes, checks from the outputs alone, and asserts the measures that must hold.
fn remesh_checked(name: &str, mesh: &TriMesh, opts: &Options, level: u32) -> param::Remesh {
    remesh_checked_with(name, mesh, opts, level, false)
}

/// The same, with or without the per-region re-solve.
fn remesh_checked_with(
    name: &str,
    mesh: &TriMesh,
    opts: &Options,
    level: u32,
    smooth: bool,
) -> param::Remesh {
    let t = tile_checked(name, mesh, opts);
    let o = RemeshOptions::default()
        .with_level(level)
        .with_measure(false)
        .with_smooth(smooth);
    let r = param::remesh(mesh, &t, &o).unwrap_or_else(|e| panic!("{name} level {level}: {e}"));
    let rep = param::check(mesh, &t, &r);
    assert!(rep.is_ok(), "{name} ({opts:?}) level {level}: {rep}");
    assert_eq!(r.measures.flipped, 0, "{name} level {level}: flipped");
    assert_eq!(
        r.measures.location_misses, 0,
        "{name} level {level}: location misses"
    );
    assert_eq!(
        r.mesh.triangles.len(),
        t.base.triangles.len() << (2 * level),
        "{name}: triangle count"
    );
    r
}

#[test]
fn every_family_remeshes_at_levels_1_to_3() {
    for (name, m) in families() {
        for cut_ratio in [0.0, 0.1] {
            let opts = Options::default().with_cut_ratio(cut_ratio);
            for level in 1..=3 {
                remesh_checked(name, &m, &opts, level);
            }
            // The re-solve may fall back per region (strip(200,1) folds in
            // rounding once); the result must check all the same.
            remesh_checked_with(name, &m, &opts, 2, true);
        }
    }
}

#[test]
fn random_meshes_and_seeds() {
    // VTILE_CASES=1000 for a longer run; VTILE_RNG to explore other cases.
    let cases = env_u64("VTILE_CASES", 120);
    let start = env_u64("VTILE_RNG", 20261216);
    let mut rng = Rng::new(start);
    for case in 0..cases {
        let (name, m) = random_mesh(&mut rng);
        let opts = random_options(&mut rng);
        let level = rng.range(1, 3);
        let smooth = rng.below(4) == 0;
        remesh_checked_with(&format!("case {case}: {name}"), &m, &opts, level, smooth);
    }
}

#[test]
fn all_seeds_extreme_remeshes() {
    // Every vertex a seed: the base mesh is the input itself.
    let m = shapes::icosphere(1);
    let opts = Options::default().with_target_tiles(m.positions.len() as u32);
    remesh_checked("icosphere(1), all seeds", &m, &opts, 2);
}

#[test]
fn level_0_is_the_base_mesh_and_same_input_same_output() {
    let m = shapes::genus(2, 3);
    let t = vtile::tile(&m, &Options::default()).unwrap();
    let r0 = param::remesh(&m, &t, &RemeshOptions::default().with_level(0)).unwrap();
    assert_eq!(r0.mesh.triangles, t.base.triangles);
    assert_eq!(r0.mesh.positions, t.base.positions);
    let o = RemeshOptions::default().with_level(2).with_measure(false);
    let a = param::remesh(&m, &t, &o).unwrap();
    let b = param::remesh(&m, &t, &o).unwrap();
    assert_eq!(a.mesh, b.mesh);
    assert_eq!(a.vertex_base, b.vertex_base);
    assert_eq!(a.refined, b.refined);
}

#[test]
fn measures_are_sane() {
    let m = shapes::torus(48, 24, 1.0, 0.4);
    let t = vtile::tile(&m, &Options::default()).unwrap();
    let mut last_rms = f64::INFINITY;
    for level in 1..=4 {
        let r = param::remesh(&m, &t, &RemeshOptions::default().with_level(level)).unwrap();
        let me = &r.measures;
        assert_eq!(me.flipped, 0);
        assert!(
            me.l2_stretch >= 1.0 - 1e-9 && me.l2_stretch.is_finite(),
            "{me:?}"
        );
        assert!(me.hausdorff < 0.2 && me.rms <= me.hausdorff, "{me:?}");
        assert!((0.0..=1.0).contains(&me.min_angle_below_10), "{me:?}");
        assert!(
            me.rms < last_rms,
            "level {level}: rms {} did not drop",
            me.rms
        );
        last_rms = me.rms;
    }
}

#[test]
fn too_large_levels_are_refused_before_allocating() {
    let m = shapes::icosphere(2);
    let t = vtile::tile(&m, &Options::default()).unwrap();
    for level in [14, 20, 40, 200] {
        match param::remesh(&m, &t, &RemeshOptions::default().with_level(level)) {
            Err(RemeshError::TooLarge { level: l, .. }) => assert_eq!(l, level),
            other => panic!("level {level}: {other:?}"),
        }
    }
    let e = param::remesh(
        &m,
        &t,
        &RemeshOptions::default().with_level(3).with_max_bytes(1000),
    )
    .unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("level 3") && msg.contains("limit 1000"),
        "{msg}"
    );
}

#[test]
fn face_based_tilings_are_refused_clearly() {
    let m = shapes::icosphere(2);
    let t = vtile::tile(
        &m,
        &Options::default().with_method(vtile::Method::FaceBased),
    )
    .unwrap();
    let e = param::remesh(&m, &t, &RemeshOptions::default()).unwrap_err();
    assert!(matches!(e, RemeshError::Unsupported(_)), "{e}");
}

#[test]
fn the_checker_rejects_broken_results() {
    let m = shapes::torus(24, 12, 1.0, 0.4);
    let t = vtile::tile(&m, &Options::default()).unwrap();
    let r = param::remesh(&m, &t, &RemeshOptions::default().with_level(2)).unwrap();
    assert!(param::check(&m, &t, &r).is_ok());
    // A folded parameter: move one interior input vertex's base point.
    let mut bad = r.clone();
    let v = (0..m.positions.len())
        .find(|&v| bad.refined_vertex_base[v].u > 0.2 && bad.refined_vertex_base[v].v > 0.2)
        .unwrap_or(0);
    bad.refined_vertex_base[v].u += 0.3;
    bad.vertex_base[v] = bad.refined_vertex_base[v];
    assert!(
        !param::check(&m, &t, &bad).is_ok(),
        "a moved parameter passed"
    );
    assert!(
        !param::check(&m, &t, &cracked(&r)).is_ok(),
        "a cracked remesh passed"
    );
    assert!(
        !param::check(&m, &t, &off_the_surface(&r)).is_ok(),
        "a vertex off the surface passed"
    );
}

/// A crack: the first remesh triangle on a duplicate of its first vertex.
fn cracked(r: &param::Remesh) -> param::Remesh {
    let mut bad = r.clone();
    let tri = bad.mesh.triangles[0];
    bad.mesh.positions.push(bad.mesh.positions[tri[0] as usize]);
    bad.mesh_vertex_base
        .push(bad.mesh_vertex_base[tri[0] as usize]);
    bad.mesh_vertex_source
        .push(bad.mesh_vertex_source[tri[0] as usize]);
    bad.mesh.triangles[0][0] = (bad.mesh.positions.len() - 1) as u32;
    bad
}

/// The last remesh vertex moved off the surface.
fn off_the_surface(r: &param::Remesh) -> param::Remesh {
    let mut bad = r.clone();
    let k = bad.mesh.positions.len() - 1;
    bad.mesh.positions[k] += glam::DVec3::splat(0.01);
    bad
}

// The parametrization and the remesh stay bit-identical through refactors:
// `tests/data/remesh_fingerprints.txt` holds the fingerprints (a hash of
// every output but the timings) the implementation gave before them.

/// The remesh's parts as FNV words.
trait EatRemesh {
    fn base_points(&mut self, ps: &[param::BasePoint]);
    fn mesh(&mut self, m: &TriMesh);
}
impl EatRemesh for common::Fnv {
    fn base_points(&mut self, ps: &[param::BasePoint]) {
        self.eat(ps.len() as u64);
        for p in ps {
            self.eat(p.face as u64);
            self.f(p.u);
            self.f(p.v);
        }
    }
    fn mesh(&mut self, m: &TriMesh) {
        self.eat(m.positions.len() as u64);
        for p in &m.positions {
            self.f(p.x);
            self.f(p.y);
            self.f(p.z);
        }
        self.eat(m.triangles.len() as u64);
        for t in &m.triangles {
            for &i in t {
                self.eat(i as u64);
            }
        }
    }
}

/// FNV-1a over every output of a remesh but the timings.
fn remesh_fingerprint(r: &param::Remesh) -> u64 {
    let mut h = common::Fnv::new();
    h.eat(r.level as u64);
    h.base_points(&r.vertex_base);
    h.mesh(&r.refined);
    h.base_points(&r.refined_vertex_base);
    for &b in &r.refined_face_base {
        h.eat(b as u64);
    }
    for f in &r.refined_face_source {
        h.eat(f.0 as u64);
    }
    h.mesh(&r.mesh);
    h.base_points(&r.mesh_vertex_base);
    for f in &r.mesh_vertex_source {
        h.eat(f.0 as u64);
    }
    let me = &r.measures;
    for n in [
        me.flipped,
        me.uniform_fallbacks,
        me.region_fallbacks,
        me.location_misses,
        me.samples_per_triangle,
    ] {
        h.eat(n as u64);
    }
    for x in [
        me.max_remesh_to_input,
        me.rms_remesh_to_input,
        me.max_input_to_remesh,
        me.rms_input_to_remesh,
        me.hausdorff,
        me.rms,
        me.l2_stretch,
        me.min_angle_below_10,
    ] {
        h.f(x);
    }
    h.0
}

/// The remesh fingerprint cases, each as a line `FP <hash> <name>`: every
/// family at levels 1–3 (and 2 with the re-solve), and seeded random cases,
/// measured; then the checker's report on broken results.
fn remesh_fingerprint_lines() -> Vec<String> {
    let mut out = Vec::new();
    let mut line = |name: String, mesh: &TriMesh, opts: &Options, level: u32, smooth: bool| {
        let t = tile_checked(&name, mesh, opts);
        let o = RemeshOptions::default()
            .with_level(level)
            .with_smooth(smooth);
        let r = param::remesh(mesh, &t, &o).unwrap_or_else(|e| panic!("{name}: {e}"));
        let rep = param::check(mesh, &t, &r);
        assert!(rep.is_ok(), "{name}: {rep}");
        out.push(format!(
            "FP {:#018x} {name} level {level} smooth {smooth}",
            remesh_fingerprint(&r)
        ));
    };
    for (name, m) in families() {
        let opts = Options::default();
        for level in 1..=3 {
            line(name.to_string(), &m, &opts, level, false);
        }
        line(name.to_string(), &m, &opts, 2, true);
    }
    let mut rng = Rng::new(20261220);
    for case in 0..20 {
        let (name, m) = random_mesh(&mut rng);
        let opts = random_options(&mut rng);
        let level = rng.range(1, 3);
        let smooth = rng.below(3) == 0;
        let name = format!(
            "case {case}: {name} seed {} tiles {} ratio {}",
            opts.seed, opts.target_tiles, opts.cut_ratio
        );
        line(name, &m, &opts, level, smooth);
    }
    // The checker's messages, in order, on the broken results of
    // `the_checker_rejects_broken_results`.
    let m = shapes::torus(24, 12, 1.0, 0.4);
    let t = vtile::tile(&m, &Options::default()).unwrap();
    let r = param::remesh(&m, &t, &RemeshOptions::default().with_level(2)).unwrap();
    let mut broken = Vec::new();
    let mut bad = r.clone();
    bad.refined_vertex_base[40].u += 0.3;
    bad.vertex_base[40] = bad.refined_vertex_base[40];
    broken.push(("moved parameter", bad));
    broken.push(("crack", cracked(&r)));
    broken.push(("off the surface", off_the_surface(&r)));
    let mut bad = r.clone();
    bad.refined_face_base[7] = (bad.refined_face_base[7] + 1) % t.base.triangles.len() as u32;
    broken.push(("wrong chart", bad));
    let mut bad = r;
    bad.refined.triangles[3].swap(0, 1);
    bad.mesh_vertex_base[5].face = u32::MAX;
    broken.push(("flipped triangle, no base point", bad));
    for (what, bad) in broken {
        let rep = param::check(&m, &t, &bad);
        assert!(!rep.is_ok(), "{what}: passed");
        let rep = rep.to_string();
        let mut h = common::Fnv::new();
        for b in rep.bytes() {
            h.eat(b as u64);
        }
        out.push(format!("FP {:#018x} checker: {what}", h.0));
    }
    out
}

/// The fingerprints recorded at the start of the refactor, the smoothing lines
/// and the checker's (default options) again when smoothing became
/// stretch-minimising and the default, when its stretch was weighted by the
/// curvature density, and the non-orientable ones when that density took
/// each normal in its chart's orientation, all again when the solves began
/// to share one sparsity pattern per region (the entries are summed in
/// another order: rounding only, the horse's RMS distance agrees to 10
/// digits), and the smoothed ones and the checker's when the diamonds came
/// (VTILE_RECORD=1 prints the current ones instead of comparing).
const REMESH_FINGERPRINTS: &str = include_str!("data/remesh_fingerprints.txt");

#[test]
fn remesh_fingerprints_are_unchanged() {
    let lines = remesh_fingerprint_lines();
    if std::env::var_os("VTILE_RECORD").is_some() {
        for l in &lines {
            println!("{l}");
        }
        return;
    }
    let want: Vec<&str> = REMESH_FINGERPRINTS.lines().collect();
    assert_eq!(lines.len(), want.len(), "number of cases");
    let changed: Vec<String> = lines
        .iter()
        .zip(&want)
        .filter(|(a, b)| a != b)
        .map(|(a, b)| format!("got {a}, want {b}"))
        .collect();
    assert!(
        changed.is_empty(),
        "{} changed: {}",
        changed.len(),
        changed.join("; ")
    );
}
