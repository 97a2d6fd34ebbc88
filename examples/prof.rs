fn main() {
    let m = vtile::shapes::torus(1000, 500, 1.0, 0.35);
    let t = std::time::Instant::now();
    let r = vtile::tile(&m, &vtile::Options::default()).unwrap();
    eprintln!("{:?} {}", t.elapsed(), r.stats.tiles);
}
