//! The ply reader on arbitrary bytes (see reader.rs for what is checked).
#![no_main]

mod reader;

libfuzzer_sys::fuzz_target!(|data: &[u8]| reader::check(reader::Format::Ply, data));
