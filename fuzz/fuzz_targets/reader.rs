// Shared by the reader targets: read `data` as `format`; whatever the bytes,
// the reader returns a mesh or a short, clear error, never a panic; a mesh
// read is consistent, and the library's verdict on it can be explained in the
// file's numbering.
use vtile_cli::meshio;

pub use meshio::Format;

/// Messages stay short: tokens are cut, lines are never echoed whole.
const MAX_MESSAGE: usize = 1000;

pub fn check(format: Format, data: &[u8]) {
    let name = std::path::Path::new("fuzz.input");
    match meshio::read_bytes(format, data, name) {
        Err(e) => {
            let msg = e.to_string();
            assert!(
                msg.len() < MAX_MESSAGE,
                "message of {} bytes: {msg}",
                msg.len()
            );
            // No Rust debug text (unless the file itself holds it, echoed).
            for debug in ["Scalar(", "PropertyDef", "Error {", "kind:"] {
                let echoed = data.windows(debug.len()).any(|w| w == debug.as_bytes());
                assert!(echoed || !msg.contains(debug), "debug text in the message: {msg}");
            }
        }
        Ok(l) => {
            let nv = l.mesh.positions.len();
            assert!(nv <= u32::MAX as usize);
            if format != Format::Stl {
                // Vertices are kept as stored: at most one per 2 bytes.
                assert!(nv <= data.len(), "{nv} vertices from {} bytes", data.len());
            }
            if let Some(msg) = l.repeated_corner() {
                assert!(msg.contains("twice"), "{msg}");
            } else if let Err(e) = vtile_core::summarize(&l.mesh) {
                let msg = l.explain(&e);
                assert!(!msg.is_empty() && msg.len() < MAX_MESSAGE, "{msg}");
            }
        }
    }
}
