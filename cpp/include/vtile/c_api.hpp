// vtile's C API (vtile.h) for C++, with no mesh library: the pieces every C++
// layer needs, written once. Used by the OpenMesh adapter
// (vtile/openmesh.hpp) and the MeshLab plugin (meshlab-plugin/); depends on
// nothing but vtile.h and the standard library, and compiles as C++14 (the
// MeshLab plugin's standard) and later.
//
//     vtile::Progress progress(my_function);          // optional
//     vt_result* raw = nullptr;
//     const vt_status s = vt_tile(&opts, xyz, n, 0, tri, 3 * m,
//                                 progress.callback(), progress.userdata(), &raw);
//     vtile::ResultPtr result(raw);                   // freed whatever happens next
//     progress.rethrow();                             // what my_function threw, if anything
//     vtile::check(s);                                // vtile::Error on failure
//     auto tiles = vtile::fetch<std::uint32_t>(result.get(), vt_result_vertex_tiles, n);
//
// SPDX-License-Identifier: MIT
#ifndef VTILE_C_API_HPP
#define VTILE_C_API_HPP

#include <vtile.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#if __cplusplus >= 201703L
#define VTILE_INLINE_VARIABLE inline
#else
#define VTILE_INLINE_VARIABLE
#endif

namespace vtile {

/// Colour (red, green, blue) of vertices and faces in no tile (tile
/// VT_NO_TILE, written as -1): a vertex in no triangle, for instance. The
/// core's grey (VT_NO_TILE_GREY), as every layer shows it.
VTILE_INLINE_VARIABLE constexpr std::array<std::uint8_t, 3> no_tile_color = {
    {VT_NO_TILE_GREY, VT_NO_TILE_GREY, VT_NO_TILE_GREY}};

/// A failure of the C API: the status it returned and the message
/// (vt_last_error(), which names the offending element), or a C++ layer's
/// own message for what it cannot pass on.
class Error : public std::runtime_error {
public:
    Error(vt_status status, const std::string& message)
        : std::runtime_error(message), status_(status) {}
    /// The status, as returned by the C API.
    vt_status status() const noexcept { return status_; }

private:
    vt_status status_;
};

/// Throws vtile::Error with vt_last_error() when `status` is not VT_OK.
inline void check(vt_status status) {
    if (status != VT_OK) throw Error(status, vt_last_error());
}

/// Frees a vt_result (vt_result_free).
struct ResultDeleter {
    void operator()(vt_result* r) const noexcept { vt_result_free(r); }
};
/// Owns a vt_result: take the handle from vt_tile into it at once.
using ResultPtr = std::unique_ptr<vt_result, ResultDeleter>;

/// Frees a vt_remesh (vt_remesh_free).
struct RemeshDeleter {
    void operator()(vt_remesh* r) const noexcept { vt_remesh_free(r); }
};
/// Owns a vt_remesh: take the handle from vt_remesh_new into it at once.
using RemeshPtr = std::unique_ptr<vt_remesh, RemeshDeleter>;

/// Copies `count` elements out of a handle (vt_result or vt_remesh) with one
/// of its copy-out getters (vt_result_vertex_tiles, vt_remesh_positions,
/// ...); vtile::Error if the getter fails.
template <class T, class Handle, class Getter>
std::vector<T> fetch(const Handle* r, Getter getter, std::size_t count) {
    std::vector<T> out(count);
    check(getter(r, out.data(), out.size()));
    return out;
}

/// Passes vt_tile's C progress callback on to a C++ function. No exception
/// may cross the C ABI: the first one the function throws is kept (the
/// function is not called again) and rethrow() throws it once vt_tile has
/// returned.
class Progress {
public:
    using Function = std::function<void(float fraction, const char* stage)>;

    /// `fn` may be empty: then callback() is NULL and nothing is reported.
    explicit Progress(Function fn = Function()) : fn_(std::move(fn)) {}
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;

    /// The callback and user data to give vt_tile.
    vt_progress_fn callback() const { return fn_ ? &Progress::call : nullptr; }
    void* userdata() { return fn_ ? this : nullptr; }
    /// Throws what the function threw, if it did.
    void rethrow() const {
        if (error_) std::rethrow_exception(error_);
    }

private:
    static void call(void* self, float fraction, const char* stage) {
        auto* p = static_cast<Progress*>(self);
        if (p->error_) return;
        try {
            p->fn_(fraction, stage != nullptr ? stage : "");
        } catch (...) {
            p->error_ = std::current_exception();
        }
    }

    Function fn_;
    std::exception_ptr error_;
};

}  // namespace vtile

#undef VTILE_INLINE_VARIABLE

#endif  // VTILE_C_API_HPP
