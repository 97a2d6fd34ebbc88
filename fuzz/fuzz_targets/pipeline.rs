//! The whole pipeline from bytes: read (the first byte picks the format),
//! tile, verify. Either a clear error comes out (a parse error, an invalid
//! mesh explained in the file's numbering, the face method's known failure)
//! or a result that the independent verifier accepts; never a panic or an
//! internal error.
#![no_main]

#[allow(dead_code)]
#[path = "../../src/bin/vtile/meshio.rs"]
mod meshio;

use meshio::Format;
use vtile::{Error, Method, Options};

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let Some((&k, file)) = data.split_first() else {
        return;
    };
    let format = [Format::Obj, Format::Off, Format::Ply, Format::Stl][usize::from(k & 3)];
    let name = std::path::Path::new("fuzz.input");
    let Ok(mut l) = meshio::read_bytes(format, file, name) else {
        return;
    };
    // Keep each run short: small meshes only.
    if l.mesh.triangles.len() > 4000 || l.mesh.positions.len() > 4000 {
        return;
    }
    if l.repeated_corner().is_some() {
        return;
    }
    let options = Options {
        seed: u64::from(k >> 4),
        target_tiles: u32::from((k >> 2) & 3) * 3,
        method: if k & 0x80 != 0 {
            Method::FaceBased
        } else {
            Method::VertexBased
        },
        ..Options::default()
    };
    if k & 0x40 != 0 {
        let mut m = l.mesh.clone();
        if meshio::round_to_f32(&mut m).is_ok() {
            l.mesh = m;
        }
    }
    match vtile::tile(&l.mesh, &options) {
        Ok(t) => {
            let report = vtile::verify::verify(&l.mesh, &t, options.cut_ratio);
            assert!(report.is_ok(), "unverified result: {report}");
        }
        Err(Error::InvalidMesh(e)) => {
            let msg = l.explain(&e);
            assert!(!msg.is_empty() && msg.len() < 2000, "{msg}");
        }
        Err(Error::MethodFailed(m)) => assert!(options.method == Method::FaceBased, "{m}"),
        Err(e) => panic!("{e}"),
    }
});
