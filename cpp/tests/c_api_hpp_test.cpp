// Tests of vtile/c_api.hpp, the mesh-agnostic C++ helpers over the C API that
// the OpenMesh adapter and the MeshLab plugin share. Compiled as C++14 (the
// MeshLab plugin's standard) and without OpenMesh.
//
// SPDX-License-Identifier: MIT

#include <vtile/c_api.hpp>

#if defined(OM_VERSION)
#error "vtile/c_api.hpp must not pull in OpenMesh (the MeshLab plugin uses it)"
#endif

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

// A torus, `nu` by `nv` quads split into triangles.
struct Torus {
    std::vector<float> xyz;
    std::vector<std::uint32_t> tri;
    std::size_t vertices = 0;
};

Torus torus(std::uint32_t nu = 24, std::uint32_t nv = 10) {
    Torus t;
    const double pi = 3.14159265358979323846;
    for (std::uint32_t i = 0; i < nu; ++i) {
        for (std::uint32_t j = 0; j < nv; ++j) {
            const double u = 2 * pi * i / nu, v = 2 * pi * j / nv, r = 1.0 + 0.35 * std::cos(v);
            t.xyz.push_back(static_cast<float>(r * std::cos(u)));
            t.xyz.push_back(static_cast<float>(r * std::sin(u)));
            t.xyz.push_back(static_cast<float>(0.35 * std::sin(v)));
        }
    }
    for (std::uint32_t i = 0; i < nu; ++i) {
        for (std::uint32_t j = 0; j < nv; ++j) {
            const std::uint32_t a = i * nv + j, b = ((i + 1) % nu) * nv + j,
                                c = ((i + 1) % nu) * nv + (j + 1) % nv, d = i * nv + (j + 1) % nv;
            t.tri.insert(t.tri.end(), {a, b, c, a, c, d});
        }
    }
    t.vertices = t.xyz.size() / 3;
    return t;
}

// vt_tile on `t` with `progress`; the result owned by a ResultPtr.
vtile::ResultPtr tile(const Torus& t, vtile::Progress& progress, vt_status& status) {
    const vt_options options = vt_options_default();
    vt_result* raw = nullptr;
    status = vt_tile(&options, t.xyz.data(), t.vertices, 0, t.tri.data(), t.tri.size(),
                     progress.callback(), progress.userdata(), &raw);
    return vtile::ResultPtr(raw);
}

TEST(CApiHpp, NoTileColorIsGrey) {
    const std::array<std::uint8_t, 3> grey = {{128, 128, 128}};
    EXPECT_EQ(vtile::no_tile_color, grey);
}

TEST(CApiHpp, CheckThrowsTheStatusAndTheCMessage) {
    EXPECT_NO_THROW(vtile::check(VT_OK));
    const vt_options options = vt_options_default();
    const float xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    vt_result* raw = nullptr;
    const vt_status status = vt_tile(&options, xyz, 3, 0, nullptr, 0, nullptr, nullptr, &raw);
    vtile::ResultPtr result(raw);
    ASSERT_EQ(status, VT_ERR_EMPTY_MESH);
    const std::string c_message = vt_last_error();
    try {
        vtile::check(status);
        ADD_FAILURE() << "no vtile::Error";
    } catch (const vtile::Error& e) {
        EXPECT_EQ(e.status(), VT_ERR_EMPTY_MESH);
        EXPECT_EQ(std::string(e.what()), c_message);
        const std::runtime_error& base = e;  // catchable as std::runtime_error
        EXPECT_FALSE(std::string(base.what()).empty());
    }
}

TEST(CApiHpp, FetchCopiesOutOrThrows) {
    const Torus t = torus();
    vtile::Progress none;
    vt_status status = VT_OK;
    const vtile::ResultPtr result = tile(t, none, status);
    ASSERT_EQ(status, VT_OK);
    ASSERT_TRUE(result);
    const auto tiles = vtile::fetch<std::uint32_t>(result.get(), vt_result_vertex_tiles, t.vertices);
    ASSERT_EQ(tiles.size(), t.vertices);
    const std::size_t n = vt_result_tile_count(result.get());
    for (const std::uint32_t tile : tiles) EXPECT_LT(tile, n);
    // One element short: the C API refuses, fetch throws its status.
    try {
        vtile::fetch<std::uint32_t>(result.get(), vt_result_vertex_tiles, t.vertices - 1);
        ADD_FAILURE() << "no vtile::Error for a short buffer";
    } catch (const vtile::Error& e) {
        EXPECT_EQ(e.status(), VT_ERR_BUFFER_TOO_SMALL) << e.what();
    }
}

TEST(CApiHpp, ProgressWithoutFunctionPassesNull) {
    vtile::Progress none;
    EXPECT_EQ(none.callback(), nullptr);
    EXPECT_EQ(none.userdata(), nullptr);
    EXPECT_NO_THROW(none.rethrow());
}

TEST(CApiHpp, ProgressReachesTheFunction) {
    int calls = 0;
    float last = -1;
    bool stages_named = true;
    vtile::Progress progress([&](float fraction, const char* stage) {
        ++calls;
        last = fraction;
        stages_named = stages_named && stage != nullptr;
    });
    EXPECT_NE(progress.callback(), nullptr);
    vt_status status = VT_OK;
    const vtile::ResultPtr result = tile(torus(), progress, status);
    ASSERT_EQ(status, VT_OK);
    EXPECT_NO_THROW(progress.rethrow());
    EXPECT_GT(calls, 0);
    EXPECT_GE(last, 0.0f);
    EXPECT_LE(last, 1.0f);
    EXPECT_TRUE(stages_named);
}

TEST(CApiHpp, ProgressKeepsTheFirstExceptionAndStopsCalling) {
    int calls = 0;
    vtile::Progress progress([&](float, const char*) {
        ++calls;
        throw std::logic_error("stop " + std::to_string(calls));
    });
    vt_status status = VT_OK;
    const vtile::ResultPtr result = tile(torus(), progress, status);
    // The exception did not cross the C API: vt_tile finished.
    EXPECT_EQ(status, VT_OK);
    EXPECT_TRUE(result);
    EXPECT_EQ(calls, 1);
    try {
        progress.rethrow();
        ADD_FAILURE() << "the exception was not kept";
    } catch (const std::logic_error& e) {
        EXPECT_EQ(std::string(e.what()), "stop 1");
    }
}

}  // namespace
