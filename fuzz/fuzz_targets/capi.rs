//! `vt_tile` on arbitrary buffers: whatever the bytes, the C entry point
//! returns a status (never a panic or an internal error), and `VT_OK` comes
//! only with a result the verifier accepts.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::ffi::CStr;
// The C API's own code, compiled in (its crate is a static library only).
#[allow(dead_code, unused_imports)]
#[path = "../../capi/src/lib.rs"]
mod ffi;
use ffi::*;

fuzz_target!(|data: &[u8]| {
    if data.len() < 8 {
        return;
    }
    let (head, rest) = data.split_at(8);
    let mut o = vt_options_default();
    o.target_tiles = u32::from(head[0] % 8);
    o.seed = u64::from(head[1]);
    o.cut_ratio = f64::from(head[2] % 64) / 256.0;
    o.method = if head[3] & 1 == 1 {
        vt_method::VT_METHOD_FACE
    } else {
        vt_method::VT_METHOD_VERTEX
    };
    // Positions: raw f32 bits (NaN, infinities, denormals) or small integers
    // with a little jitter, which give real surfaces more often.
    let nv = usize::from(head[4] % 48);
    let raw = head[5] & 1 == 1;
    let need = if raw { 12 * nv } else { 3 * nv };
    if rest.len() < need {
        return;
    }
    let (pbytes, ibytes) = rest.split_at(need);
    let positions: Vec<f32> = if raw {
        pbytes
            .chunks_exact(4)
            .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
            .collect()
    } else {
        pbytes
            .iter()
            .enumerate()
            .map(|(i, &b)| f32::from(b % 16) + 0.01 * (i % 7) as f32)
            .collect()
    };
    // Indices: one byte each, mostly in range, a few beyond it.
    let modulus = nv as u32 + u32::from(head[6] % 3);
    let mut indices: Vec<u32> = ibytes
        .iter()
        .map(|&b| {
            if modulus == 0 {
                u32::from(b)
            } else {
                u32::from(b) % modulus
            }
        })
        .collect();
    if head[7] & 1 == 0 {
        indices.truncate(indices.len() / 3 * 3);
    }
    let mut r: *mut vt_result = std::ptr::null_mut();
    // SAFETY: every pointer is valid for the length passed with it.
    let status = unsafe {
        vt_tile(
            &o,
            if positions.is_empty() {
                std::ptr::null()
            } else {
                positions.as_ptr()
            },
            nv,
            0,
            if indices.is_empty() {
                std::ptr::null()
            } else {
                indices.as_ptr()
            },
            indices.len(),
            None,
            std::ptr::null_mut(),
            &mut r,
        )
    };
    // SAFETY: vt_last_error never returns NULL.
    let msg = unsafe { CStr::from_ptr(vt_last_error()) }
        .to_string_lossy()
        .into_owned();
    assert!(
        status != vt_status::VT_ERR_PANIC && status != vt_status::VT_ERR_INTERNAL,
        "status {status:?}: {msg}"
    );
    if status != vt_status::VT_OK {
        assert!(r.is_null());
        assert!(!msg.is_empty(), "status {status:?} without a message");
        return;
    }
    assert!(!r.is_null());
    // SAFETY: `r` is a live handle.
    unsafe {
        let v = vt_result_verify(r, o.cut_ratio);
        let vmsg = CStr::from_ptr(vt_last_error())
            .to_string_lossy()
            .into_owned();
        let mut stats = std::mem::zeroed::<vt_run_stats>();
        assert_eq!(vt_result_run_stats(r, &mut stats), vt_status::VT_OK);
        assert_eq!(
            v,
            vt_status::VT_OK,
            "vt_tile returned VT_OK for a result the verifier rejects: {vmsg}"
        );
        assert_eq!(stats.verified, 1, "VT_OK with stats.verified = 0");
        vt_result_free(r);
    }
});
