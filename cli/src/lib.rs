//! The file side of the `vtile` command line, as a library so that the
//! examples (benchmark, Table 1) and the fuzzers read meshes exactly as the
//! command line does: mesh readers and the PLY writer (`meshio`), and
//! report.json (`report`).
#![forbid(unsafe_code)]

pub mod meshio;
pub mod report;
