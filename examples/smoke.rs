use vtile::*;
fn run(name: &str, m: &TriMesh, o: &Options) {
    match tile(m, o) {
        Ok(t) => {
            let r = verify::verify(m, &t, o.cut_ratio);
            println!(
                "{name}: tiles {} restarts {} (disk {} bnd {} cuts {} simp {} r5 {}) rem5 {} -> {}",
                t.stats.tiles,
                t.stats.restarts,
                t.stats.seeds_disk,
                t.stats.seeds_boundary_seed,
                t.stats.seeds_cuts,
                t.stats.seeds_simplicial,
                t.stats.seeds_cut_ratio,
                t.stats.cut_ratio_violations,
                r
            );
        }
        Err(e) => println!("{name}: ERROR {e}"),
    }
}
fn main() {
    let o = Options::default();
    run("tet", &shapes::tetrahedron(), &o);
    run("tri", &shapes::single_triangle(), &o);
    run("ico2", &shapes::icosphere(2), &o);
    run("torus", &shapes::torus(48, 24, 1.0, 0.4), &o);
    run("disc", &shapes::disc(10, 32), &o);
    run("genus3", &shapes::genus(3, 4), &o);
    run("moebius", &shapes::moebius(60, 6), &o);
    run("klein", &shapes::klein_bottle(40, 20), &o);
    run("strip", &shapes::strip(100, 2), &o);
    run("demo", &shapes::demo(), &o);
}
