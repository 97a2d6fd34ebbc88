use vtile_shapes as shapes;
fn main() {
    let m = shapes::scan_like(708, 400, 150, 1);
    for _ in 0..3 {
        let t = std::time::Instant::now();
        let tl = vtile::tile(&m, &vtile::Options::default()).unwrap();
        eprintln!("tile {:.0} conn {:.0} tiling {:.0} first {:.0} restarts {} first-restarts {} initial {}", t.elapsed().as_secs_f64()*1e3, tl.stats.ms_connectivity, tl.stats.ms_tiling, tl.stats.ms_first_check, tl.stats.restarts, tl.stats.restarts_first_check, tl.stats.seeds_initial);
    }
}
