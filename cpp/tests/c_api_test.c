/*
 * Tests of vtile's C API (include/vtile.h), in plain C11 with no framework.
 *
 * Usage: vt_c_api_test [arguments|mesh_errors|tiling]...  (no argument: all)
 *
 *   arguments    checks done by the C layer itself: NULL pointers, counts,
 *                strides, options, status strings, version, NULL handles.
 *   mesh_errors  every invalid-mesh status and its message (from the Rust
 *                validator behind vt_tile).
 *   tiling       the happy path: tiles a torus, an open grid and a mesh with
 *                an unreferenced vertex, copies every output, checks sizes and
 *                invariants, every getter's "buffer too small" case,
 *                determinism and the verifier.
 *
 * A failed CHECK prints file:line, the condition and vt_last_error(), and
 * exits with status 1.
 */
#include "vtile.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static unsigned long checks_done = 0;

#define CHECK(cond)                                                                     \
    do {                                                                                \
        ++checks_done;                                                                  \
        if (!(cond)) {                                                                  \
            fprintf(stderr, "%s:%d: CHECK failed: %s\n  last error: \"%s\"\n", __FILE__, \
                    __LINE__, #cond, vt_last_error());                                  \
            exit(1);                                                                    \
        }                                                                               \
    } while (0)

/* `expr` (a call returning vt_status) returns `want`. */
#define CHECK_STATUS(expr, want)                                                         \
    do {                                                                                 \
        vt_status got_ = (expr);                                                         \
        ++checks_done;                                                                   \
        if (got_ != (want)) {                                                            \
            fprintf(stderr,                                                              \
                    "%s:%d: %s\n  returned %d (%s), expected %s\n  last error: \"%s\"\n", \
                    __FILE__, __LINE__, #expr, (int)got_, vt_status_str(got_), #want,    \
                    vt_last_error());                                                    \
            exit(1);                                                                     \
        }                                                                                \
    } while (0)

/* The last error message contains `text`. */
#define CHECK_MESSAGE(text)                                                                 \
    do {                                                                                    \
        ++checks_done;                                                                      \
        if (strstr(vt_last_error(), (text)) == NULL) {                                      \
            fprintf(stderr, "%s:%d: last error \"%s\"\n  does not contain \"%s\"\n", __FILE__, \
                    __LINE__, vt_last_error(), (text));                                     \
            exit(1);                                                                        \
        }                                                                                   \
    } while (0)

static const double PI = 3.14159265358979323846;

static void *xmalloc(size_t bytes) {
    void *p = malloc(bytes ? bytes : 1);
    if (p == NULL) {
        fprintf(stderr, "out of memory (%lu bytes)\n", (unsigned long)bytes);
        exit(1);
    }
    return p;
}

/* ------------------------------------------------------------------------ */
/* Meshes */

typedef struct mesh {
    size_t vertex_count;
    size_t triangle_count;
    float *positions;  /* x, y, z per vertex, tightly packed */
    uint32_t *indices; /* three per triangle */
} mesh;

static mesh mesh_alloc(size_t vertex_count, size_t triangle_count) {
    mesh m;
    m.vertex_count = vertex_count;
    m.triangle_count = triangle_count;
    m.positions = xmalloc(3 * vertex_count * sizeof(float));
    m.indices = xmalloc(3 * triangle_count * sizeof(uint32_t));
    return m;
}

static void mesh_free(mesh *m) {
    free(m->positions);
    free(m->indices);
    m->positions = NULL;
    m->indices = NULL;
}

/* A closed torus: a `nu` x `nv` grid of quads, each split into two triangles. */
static mesh make_torus(unsigned nu, unsigned nv, double major, double minor) {
    mesh m = mesh_alloc((size_t)nu * nv, 2 * (size_t)nu * nv);
    unsigned i, j;
    for (i = 0; i < nu; ++i) {
        for (j = 0; j < nv; ++j) {
            double u = 2 * PI * i / nu, v = 2 * PI * j / nv;
            float *p = m.positions + 3 * ((size_t)i * nv + j);
            p[0] = (float)((major + minor * cos(v)) * cos(u));
            p[1] = (float)((major + minor * cos(v)) * sin(u));
            p[2] = (float)(minor * sin(v));
        }
    }
    for (i = 0; i < nu; ++i) {
        for (j = 0; j < nv; ++j) {
            uint32_t a = i * nv + j, b = ((i + 1) % nu) * nv + j;
            uint32_t c = ((i + 1) % nu) * nv + (j + 1) % nv, d = i * nv + (j + 1) % nv;
            uint32_t *t = m.indices + 6 * ((size_t)i * nv + j);
            t[0] = a, t[1] = b, t[2] = c;
            t[3] = a, t[4] = c, t[5] = d;
        }
    }
    return m;
}

/* An open, gently curved grid of `nx` x `ny` vertices (one boundary loop),
 * followed by `extra` vertices that no triangle uses. */
static mesh make_grid(unsigned nx, unsigned ny, unsigned extra) {
    mesh m = mesh_alloc((size_t)nx * ny + extra, 2 * (size_t)(nx - 1) * (ny - 1));
    unsigned i, j;
    for (j = 0; j < ny; ++j) {
        for (i = 0; i < nx; ++i) {
            double x = (double)i / (nx - 1), y = (double)j / (ny - 1);
            float *p = m.positions + 3 * ((size_t)j * nx + i);
            p[0] = (float)x;
            p[1] = (float)y;
            p[2] = (float)(0.05 * sin(3 * x) * cos(2 * y));
        }
    }
    for (i = 0; i < extra; ++i) {
        float *p = m.positions + 3 * ((size_t)nx * ny + i);
        p[0] = 5.0f + (float)i, p[1] = 5.0f, p[2] = 5.0f;
    }
    for (j = 0; j + 1 < ny; ++j) {
        for (i = 0; i + 1 < nx; ++i) {
            uint32_t a = j * nx + i, b = a + 1, c = a + nx + 1, d = a + nx;
            uint32_t *t = m.indices + 6 * ((size_t)j * (nx - 1) + i);
            t[0] = a, t[1] = b, t[2] = c;
            t[3] = a, t[4] = c, t[5] = d;
        }
    }
    return m;
}

/* The positions with `floats_per_vertex` floats per vertex (stride = 4 * that). */
static float *strided_f32(const mesh *m, size_t floats_per_vertex) {
    float *out = xmalloc(m->vertex_count * floats_per_vertex * sizeof(float));
    size_t v, k;
    for (v = 0; v < m->vertex_count; ++v) {
        for (k = 0; k < floats_per_vertex; ++k) {
            out[v * floats_per_vertex + k] = k < 3 ? m->positions[3 * v + k] : -1.0f;
        }
    }
    return out;
}

/* The positions as doubles, `doubles_per_vertex` per vertex. */
static double *strided_f64(const mesh *m, size_t doubles_per_vertex) {
    double *out = xmalloc(m->vertex_count * doubles_per_vertex * sizeof(double));
    size_t v, k;
    for (v = 0; v < m->vertex_count; ++v) {
        for (k = 0; k < doubles_per_vertex; ++k) {
            out[v * doubles_per_vertex + k] = k < 3 ? (double)m->positions[3 * v + k] : -1.0;
        }
    }
    return out;
}

static int compare_u64(const void *a, const void *b) {
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return x < y ? -1 : x > y;
}

/* Euler characteristic V - E + F of a triangle list over `vertex_count`
 * vertices, counting only the vertices that some triangle uses. */
static long euler_characteristic(const uint32_t *indices, size_t triangle_count,
                                 size_t vertex_count) {
    uint64_t *edges = xmalloc(3 * triangle_count * sizeof(uint64_t));
    unsigned char *used = calloc(vertex_count ? vertex_count : 1, 1);
    size_t f, k, e, unique = 0, vertices = 0;
    CHECK(used != NULL);
    for (f = 0; f < triangle_count; ++f) {
        for (k = 0; k < 3; ++k) {
            uint32_t a = indices[3 * f + k], b = indices[3 * f + (k + 1) % 3];
            uint32_t lo = a < b ? a : b, hi = a < b ? b : a;
            edges[3 * f + k] = ((uint64_t)lo << 32) | hi;
            used[a] = 1;
        }
    }
    qsort(edges, 3 * triangle_count, sizeof(uint64_t), compare_u64);
    for (e = 0; e < 3 * triangle_count; ++e) {
        unique += e == 0 || edges[e] != edges[e - 1];
    }
    for (k = 0; k < vertex_count; ++k) {
        vertices += used[k];
    }
    free(edges);
    free(used);
    return (long)vertices - (long)unique + (long)triangle_count;
}

/* ------------------------------------------------------------------------ */
/* Copying outputs. Each helper also checks the getter's failure cases: NULL
 * result, NULL buffer with a length, buffer one element too small (nothing
 * written), and a larger buffer (only the data written). */

typedef vt_status (*u32_getter)(const vt_result *, uint32_t *, size_t);
typedef vt_status (*f64_getter)(const vt_result *, double *, size_t);

static uint32_t *get_u32(const vt_result *r, u32_getter get, size_t n) {
    uint32_t *buf = xmalloc((n + 1) * sizeof(uint32_t));
    uint32_t *pristine = xmalloc((n + 1) * sizeof(uint32_t));
    memset(buf, 0xAB, (n + 1) * sizeof(uint32_t));
    memcpy(pristine, buf, (n + 1) * sizeof(uint32_t));
    CHECK_STATUS(get(NULL, buf, n), VT_ERR_NULL_ARGUMENT);
    CHECK_MESSAGE("`result` is NULL");
    CHECK_STATUS(get(r, NULL, n + 1), VT_ERR_NULL_ARGUMENT);
    CHECK_MESSAGE("`out` is NULL");
    if (n > 0) {
        CHECK_STATUS(get(r, NULL, 0), VT_ERR_BUFFER_TOO_SMALL);
        CHECK_STATUS(get(r, buf, n - 1), VT_ERR_BUFFER_TOO_SMALL);
        CHECK_MESSAGE("need");
        CHECK(memcmp(buf, pristine, (n + 1) * sizeof(uint32_t)) == 0);
    } else {
        CHECK_STATUS(get(r, NULL, 0), VT_OK);
    }
    CHECK_STATUS(get(r, buf, n + 1), VT_OK);
    CHECK(vt_last_error()[0] == '\0');
    CHECK(buf[n] == pristine[n]);
    free(pristine);
    return buf;
}

static double *get_f64(const vt_result *r, f64_getter get, size_t n) {
    double *buf = xmalloc((n + 1) * sizeof(double));
    double *pristine = xmalloc((n + 1) * sizeof(double));
    memset(buf, 0xAB, (n + 1) * sizeof(double));
    memcpy(pristine, buf, (n + 1) * sizeof(double));
    CHECK_STATUS(get(NULL, buf, n), VT_ERR_NULL_ARGUMENT);
    CHECK_STATUS(get(r, NULL, n + 1), VT_ERR_NULL_ARGUMENT);
    if (n > 0) {
        CHECK_STATUS(get(r, NULL, 0), VT_ERR_BUFFER_TOO_SMALL);
        CHECK_STATUS(get(r, buf, n - 1), VT_ERR_BUFFER_TOO_SMALL);
        CHECK(memcmp(buf, pristine, (n + 1) * sizeof(double)) == 0);
    }
    CHECK_STATUS(get(r, buf, n + 1), VT_OK);
    CHECK(memcmp(buf + n, pristine + n, sizeof(double)) == 0);
    free(pristine);
    return buf;
}

static vt_new_vertex *get_new_vertices(const vt_result *r, size_t n) {
    vt_new_vertex *buf = xmalloc((n + 1) * sizeof(vt_new_vertex));
    vt_new_vertex *pristine = xmalloc((n + 1) * sizeof(vt_new_vertex));
    memset(buf, 0xAB, (n + 1) * sizeof(vt_new_vertex));
    memcpy(pristine, buf, (n + 1) * sizeof(vt_new_vertex));
    CHECK_STATUS(vt_result_new_vertex_sources(NULL, buf, n), VT_ERR_NULL_ARGUMENT);
    CHECK_STATUS(vt_result_new_vertex_sources(r, NULL, n + 1), VT_ERR_NULL_ARGUMENT);
    if (n > 0) {
        CHECK_STATUS(vt_result_new_vertex_sources(r, buf, n - 1), VT_ERR_BUFFER_TOO_SMALL);
        CHECK(memcmp(buf, pristine, (n + 1) * sizeof(vt_new_vertex)) == 0);
    }
    CHECK_STATUS(vt_result_new_vertex_sources(r, buf, n + 1), VT_OK);
    CHECK(memcmp(buf + n, pristine + n, sizeof(vt_new_vertex)) == 0);
    free(pristine);
    return buf;
}

static vt_tile_stats *get_tile_stats(const vt_result *r, size_t n) {
    vt_tile_stats *buf = xmalloc((n + 1) * sizeof(vt_tile_stats));
    vt_tile_stats *pristine = xmalloc((n + 1) * sizeof(vt_tile_stats));
    memset(buf, 0xAB, (n + 1) * sizeof(vt_tile_stats));
    memcpy(pristine, buf, (n + 1) * sizeof(vt_tile_stats));
    CHECK_STATUS(vt_result_tile_stats(NULL, buf, n), VT_ERR_NULL_ARGUMENT);
    CHECK_STATUS(vt_result_tile_stats(r, NULL, n + 1), VT_ERR_NULL_ARGUMENT);
    if (n > 0) {
        CHECK_STATUS(vt_result_tile_stats(r, buf, n - 1), VT_ERR_BUFFER_TOO_SMALL);
        CHECK(memcmp(buf, pristine, (n + 1) * sizeof(vt_tile_stats)) == 0);
    }
    CHECK_STATUS(vt_result_tile_stats(r, buf, n + 1), VT_OK);
    CHECK(memcmp(buf + n, pristine + n, sizeof(vt_tile_stats)) == 0);
    free(pristine);
    return buf;
}

static int close_to(double a, double b) {
    return fabs(a - b) <= 1e-9 * (1.0 + fabs(a) + fabs(b));
}

/* ------------------------------------------------------------------------ */
/* Section: arguments */

static void test_status_strings(void) {
    int s;
    const char *unknown = vt_status_str(9999);
    CHECK(unknown != NULL && strcmp(unknown, "unknown status") == 0);
    CHECK(strcmp(vt_status_str(VT_ERR_TOO_LARGE + 1), "unknown status") == 0);
    CHECK(strcmp(vt_status_str(UINT32_MAX), "unknown status") == 0);
    for (s = VT_OK; s <= VT_ERR_TOO_LARGE; ++s) {
        const char *text = vt_status_str((uint32_t)s);
        int t;
        CHECK(text != NULL && text[0] != '\0');
        CHECK(strcmp(text, unknown) != 0);
        for (t = VT_OK; t < s; ++t) {
            CHECK(strcmp(text, vt_status_str((uint32_t)t)) != 0);
        }
    }
    /* The fixed values. */
    CHECK(VT_OK == 0 && VT_ERR_NULL_ARGUMENT == 1 && VT_ERR_INVALID_ARGUMENT == 2);
    CHECK(VT_ERR_BUFFER_TOO_SMALL == 3 && VT_ERR_EMPTY_MESH == 4);
    CHECK(VT_ERR_NON_MANIFOLD_VERTEX == 10 && VT_ERR_UNSUPPORTED == 11);
    CHECK(VT_ERR_INTERNAL == 12 && VT_ERR_PANIC == 13);
    CHECK(VT_ERR_VERIFICATION_FAILED == 14 && VT_ERR_METHOD_FAILED == 15);
    CHECK(VT_ERR_TOO_LARGE == 16);
}

static void test_version_and_defaults(void) {
    char expected[64];
    vt_options o = vt_options_default();
    snprintf(expected, sizeof expected, "%d.%d.%d", VT_VERSION_MAJOR, VT_VERSION_MINOR,
             VT_VERSION_PATCH);
    CHECK(vt_version() != NULL);
    CHECK(strcmp(vt_version(), expected) == 0);
    CHECK(o.target_tiles == 0);
    CHECK(o.seed == 0);
    CHECK(o.cut_ratio == 0.1);
    CHECK(o.method == VT_METHOD_VERTEX);
    CHECK(VT_METHOD_VERTEX == 0 && VT_METHOD_FACE == 1);
    CHECK(VT_NO_TILE == 0xFFFFFFFFu && VT_NO_INDEX == 0xFFFFFFFFu);
}

static void test_null_handles(void) {
    vt_run_stats stats;
    uint32_t u;
    double d;
    vt_new_vertex nv;
    vt_tile_stats ts;
    vt_result_free(NULL);
    CHECK(vt_result_tile_count(NULL) == 0);
    CHECK(vt_result_vertex_count(NULL) == 0);
    CHECK(vt_result_triangle_count(NULL) == 0);
    CHECK(vt_result_base_vertex_count(NULL) == 0);
    CHECK(vt_result_base_triangle_count(NULL) == 0);
    CHECK(vt_result_retri_vertex_count(NULL) == 0);
    CHECK(vt_result_retri_triangle_count(NULL) == 0);
    CHECK(vt_result_new_vertex_count(NULL) == 0);
    CHECK_STATUS(vt_result_vertex_tiles(NULL, &u, 1), VT_ERR_NULL_ARGUMENT);
    CHECK_MESSAGE("vt_result_vertex_tiles: `result` is NULL");
    CHECK_STATUS(vt_result_tile_seeds(NULL, &u, 1), VT_ERR_NULL_ARGUMENT);
    CHECK_STATUS(vt_result_base_positions(NULL, &d, 1), VT_ERR_NULL_ARGUMENT);
    CHECK_STATUS(vt_result_base_indices(NULL, &u, 1), VT_ERR_NULL_ARGUMENT);
    CHECK_STATUS(vt_result_base_face_source(NULL, &u, 1), VT_ERR_NULL_ARGUMENT);
    CHECK_STATUS(vt_result_retri_positions(NULL, &d, 1), VT_ERR_NULL_ARGUMENT);
    CHECK_STATUS(vt_result_retri_indices(NULL, &u, 1), VT_ERR_NULL_ARGUMENT);
    CHECK_STATUS(vt_result_retri_face_tile(NULL, &u, 1), VT_ERR_NULL_ARGUMENT);
    CHECK_STATUS(vt_result_retri_face_source(NULL, &u, 1), VT_ERR_NULL_ARGUMENT);
    CHECK_STATUS(vt_result_new_vertex_sources(NULL, &nv, 1), VT_ERR_NULL_ARGUMENT);
    CHECK_STATUS(vt_result_tile_stats(NULL, &ts, 1), VT_ERR_NULL_ARGUMENT);
    CHECK_STATUS(vt_result_run_stats(NULL, &stats), VT_ERR_NULL_ARGUMENT);
    CHECK_MESSAGE("vt_result_run_stats: `result` is NULL");
    CHECK_STATUS(vt_result_verify(NULL, 0.1), VT_ERR_NULL_ARGUMENT);
    CHECK_MESSAGE("vt_result_verify: `result` is NULL");
}

/* vt_tile and vt_tile_f64 refuse bad arguments before looking at the mesh,
 * and leave `*out` alone. */
static void test_tile_arguments(void) {
    mesh m = make_grid(3, 3, 0);
    double *pd = strided_f64(&m, 3);
    int anchor = 0;
    vt_result *const sentinel = (vt_result *)(void *)&anchor;
    vt_result *out = sentinel;
    vt_options o = vt_options_default();
    unsigned bad_method = 7;
    size_t nv = m.vertex_count, ni = 3 * m.triangle_count;

    /* NULL pointers, each argument in turn. */
    CHECK_STATUS(vt_tile(NULL, m.positions, nv, 0, m.indices, ni, NULL, NULL, NULL),
                 VT_ERR_NULL_ARGUMENT);
    CHECK_MESSAGE("vt_tile: `out` is NULL");
    CHECK_STATUS(vt_tile(NULL, NULL, nv, 0, m.indices, ni, NULL, NULL, &out),
                 VT_ERR_NULL_ARGUMENT);
    CHECK_MESSAGE("`positions` is NULL but its length is 9");
    CHECK_STATUS(vt_tile(NULL, m.positions, nv, 0, NULL, ni, NULL, NULL, &out),
                 VT_ERR_NULL_ARGUMENT);
    CHECK_MESSAGE("`indices` is NULL but its length is 24");
    CHECK_STATUS(vt_tile_f64(NULL, pd, nv, 0, m.indices, ni, NULL, NULL, NULL),
                 VT_ERR_NULL_ARGUMENT);
    CHECK_MESSAGE("vt_tile_f64: `out` is NULL");
    CHECK_STATUS(vt_tile_f64(NULL, NULL, nv, 0, m.indices, ni, NULL, NULL, &out),
                 VT_ERR_NULL_ARGUMENT);
    CHECK_MESSAGE("`positions` is NULL");
    CHECK_STATUS(vt_tile_f64(NULL, pd, nv, 0, NULL, ni, NULL, NULL, &out),
                 VT_ERR_NULL_ARGUMENT);
    CHECK_MESSAGE("`indices` is NULL");
    CHECK(out == sentinel);

    /* index_count not a multiple of 3. */
    CHECK_STATUS(vt_tile(NULL, m.positions, nv, 0, m.indices, ni - 1, NULL, NULL, &out),
                 VT_ERR_INVALID_ARGUMENT);
    CHECK_MESSAGE("index_count 23 is not a multiple of 3");
    CHECK_STATUS(vt_tile_f64(NULL, pd, nv, 0, m.indices, 1, NULL, NULL, &out),
                 VT_ERR_INVALID_ARGUMENT);
    CHECK_MESSAGE("index_count 1 is not a multiple of 3");

    /* Counts that do not fit 32-bit indices (checked before any read). */
    CHECK_STATUS(vt_tile(NULL, m.positions, (size_t)UINT32_MAX, 0, m.indices, ni, NULL, NULL,
                         &out),
                 VT_ERR_INVALID_ARGUMENT);
    CHECK_MESSAGE("vertex_count 4294967295 does not fit 32-bit indices");
#if SIZE_MAX > UINT32_MAX
    CHECK_STATUS(vt_tile(NULL, m.positions, (size_t)UINT32_MAX + 1, 0, m.indices, ni, NULL,
                         NULL, &out),
                 VT_ERR_INVALID_ARGUMENT);
    CHECK_MESSAGE("vertex_count 4294967296");
    /* 2^32 + 2 is a multiple of 3. */
    CHECK_STATUS(vt_tile_f64(NULL, pd, nv, 0, m.indices, (size_t)UINT32_MAX + 3, NULL, NULL,
                             &out),
                 VT_ERR_INVALID_ARGUMENT);
    CHECK_MESSAGE("index_count 4294967298 does not fit 32 bits");
#endif

    /* Strides shorter than a position. */
    CHECK_STATUS(vt_tile(NULL, m.positions, nv, 8, m.indices, ni, NULL, NULL, &out),
                 VT_ERR_INVALID_ARGUMENT);
    CHECK_MESSAGE("stride_bytes 8 is less than three floats (12 bytes)");
    CHECK_STATUS(vt_tile_f64(NULL, pd, nv, 16, m.indices, ni, NULL, NULL, &out),
                 VT_ERR_INVALID_ARGUMENT);
    CHECK_MESSAGE("stride_bytes 16 is less than three doubles (24 bytes)");

    /* A method outside the enum (set through memcpy, as from foreign code). */
    memcpy(&o.method, &bad_method, sizeof bad_method);
    CHECK(sizeof o.method == sizeof bad_method);
    CHECK_STATUS(vt_tile(&o, m.positions, nv, 0, m.indices, ni, NULL, NULL, &out),
                 VT_ERR_INVALID_ARGUMENT);
    CHECK_MESSAGE("method is 7");
    CHECK(out == sentinel);

    free(pd);
    mesh_free(&m);
}

static void section_arguments(void) {
    test_status_strings();
    test_version_and_defaults();
    test_null_handles();
    test_tile_arguments();
}

/* ------------------------------------------------------------------------ */
/* Section: mesh_errors */

/* vt_tile on this mesh fails with `want`, leaves `*out` alone, and the
 * message contains `text1` and `text2`. */
static void expect_mesh_error(const char *what, const float *positions, size_t vertex_count,
                              const uint32_t *indices, size_t index_count, vt_status want,
                              const char *text1, const char *text2) {
    int anchor = 0;
    vt_result *const sentinel = (vt_result *)(void *)&anchor;
    vt_result *out = sentinel;
    vt_status got = vt_tile(NULL, positions, vertex_count, 0, indices, index_count, NULL, NULL,
                            &out);
    if (got != want) {
        fprintf(stderr, "%s: %s: vt_tile returned %d (%s), expected %d (%s)\n  last error: %s\n",
                __FILE__, what, (int)got, vt_status_str(got), (int)want, vt_status_str(want),
                vt_last_error());
    }
    CHECK(got == want);
    CHECK(out == sentinel);
    CHECK_MESSAGE("vt_tile: invalid mesh: ");
    CHECK_MESSAGE(text1);
    CHECK_MESSAGE(text2);
}

static void section_mesh_errors(void) {
    /* A unit square of two triangles, plus spare vertices 4 and 5. */
    float square[] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 2, 0, 0, 2, 1, 0};
    double square_d[18];
    size_t k;
    for (k = 0; k < 18; ++k) {
        square_d[k] = square[k];
    }

    expect_mesh_error("empty", NULL, 0, NULL, 0, VT_ERR_EMPTY_MESH, "empty mesh",
                      "0 vertices and 0 triangles");
    expect_mesh_error("no triangles", square, 4, NULL, 0, VT_ERR_EMPTY_MESH, "empty mesh",
                      "4 vertices and 0 triangles");
    {
        /* Triangles 1 and 2 refer to vertex 99 of 4. */
        uint32_t t[] = {0, 1, 2, 0, 2, 99, 99, 1, 0};
        expect_mesh_error("index out of range", square, 4, t, 9, VT_ERR_INDEX_OUT_OF_RANGE,
                          "triangle 1 refers to vertex 99, but the mesh has 4 vertices",
                          "(2 triangles");
    }
    {
        uint32_t t[] = {0, 1, 2, 0, 2, 3};
        float bad[12];
        memcpy(bad, square, sizeof bad);
        bad[3 * 2 + 1] = NAN; /* vertex 2 */
        expect_mesh_error("NaN", bad, 4, t, 6, VT_ERR_NON_FINITE_COORDINATE, "vertex 2",
                          "(1 such vertex)");
    }
    {
        /* Infinite coordinates through the double entry point. */
        uint32_t t[] = {0, 1, 2, 0, 2, 3};
        int anchor = 0;
        vt_result *out = (vt_result *)(void *)&anchor;
        double bad[12];
        memcpy(bad, square_d, sizeof bad);
        bad[3 * 3 + 2] = INFINITY; /* vertex 3 */
        bad[3 * 1 + 0] = -INFINITY; /* vertex 1 */
        CHECK_STATUS(vt_tile_f64(NULL, bad, 4, 0, t, 6, NULL, NULL, &out),
                     VT_ERR_NON_FINITE_COORDINATE);
        CHECK(out == (vt_result *)(void *)&anchor);
        CHECK_MESSAGE("vt_tile_f64: invalid mesh: vertex 1 has a coordinate that is NaN, infinite or beyond 1e150 in magnitude");
        CHECK_MESSAGE("(2 such vertices)");
    }
    {
        uint32_t t[] = {0, 1, 2, 0, 3, 3};
        expect_mesh_error("repeated index", square, 4, t, 6, VT_ERR_REPEATED_INDEX, "triangle 1",
                          "same vertex twice");
    }
    {
        uint32_t t[] = {0, 1, 2, 0, 2, 3, 0, 1, 2};
        expect_mesh_error("duplicate triangle", square, 4, t, 9, VT_ERR_DUPLICATE_TRIANGLE,
                          "triangle 2", "triangle 0");
    }
    {
        /* Edge (0, 1) in three triangles. */
        uint32_t t[] = {0, 1, 2, 1, 0, 3, 0, 1, 4};
        expect_mesh_error("non-manifold edge", square, 5, t, 9, VT_ERR_NON_MANIFOLD_EDGE,
                          "edge (0, 1)", "3 triangles");
    }
    {
        /* A bow tie: two triangles touching at vertex 2 only. */
        uint32_t t[] = {0, 1, 2, 2, 4, 5};
        expect_mesh_error("bow tie", square, 6, t, 6, VT_ERR_NON_MANIFOLD_VERTEX, "vertex 2",
                          "2 separate fans");
    }
}

/* ------------------------------------------------------------------------ */
/* Section: tiling */

typedef struct progress_log {
    unsigned calls;
    unsigned bad;
    float last;
} progress_log;

static void on_progress(void *userdata, float fraction, const char *stage) {
    progress_log *seen = userdata;
    ++seen->calls;
    if (!(fraction >= 0.0f && fraction <= 1.0f) || stage == NULL || stage[0] == '\0') {
        ++seen->bad;
    }
    seen->last = fraction;
}

/* Everything a result holds, copied out. */
typedef struct outputs {
    size_t tiles, base_vertices, base_triangles, retri_vertices, retri_triangles, new_vertices;
    uint32_t *vertex_tile, *tile_seed, *base_indices, *base_face_source;
    uint32_t *retri_indices, *retri_face_tile, *retri_face_source;
    double *base_positions, *retri_positions;
    vt_new_vertex *new_vertex;
    vt_tile_stats *tile_stats;
    vt_run_stats stats;
} outputs;

static outputs copy_outputs(const vt_result *r) {
    outputs o;
    o.tiles = vt_result_tile_count(r);
    o.base_vertices = vt_result_base_vertex_count(r);
    o.base_triangles = vt_result_base_triangle_count(r);
    o.retri_vertices = vt_result_retri_vertex_count(r);
    o.retri_triangles = vt_result_retri_triangle_count(r);
    o.new_vertices = vt_result_new_vertex_count(r);
    o.vertex_tile = get_u32(r, vt_result_vertex_tiles, vt_result_vertex_count(r));
    o.tile_seed = get_u32(r, vt_result_tile_seeds, o.tiles);
    o.base_positions = get_f64(r, vt_result_base_positions, 3 * o.base_vertices);
    o.base_indices = get_u32(r, vt_result_base_indices, 3 * o.base_triangles);
    o.base_face_source = get_u32(r, vt_result_base_face_source, o.base_triangles);
    o.retri_positions = get_f64(r, vt_result_retri_positions, 3 * o.retri_vertices);
    o.retri_indices = get_u32(r, vt_result_retri_indices, 3 * o.retri_triangles);
    o.retri_face_tile = get_u32(r, vt_result_retri_face_tile, o.retri_triangles);
    o.retri_face_source = get_u32(r, vt_result_retri_face_source, o.retri_triangles);
    o.new_vertex = get_new_vertices(r, o.new_vertices);
    o.tile_stats = get_tile_stats(r, o.tiles);
    {
        /* Colours: 3 bytes per tile; adjacent tiles (sharing a triangle) differ. */
        size_t n = 3 * o.tiles, f;
        unsigned char *c = malloc(n);
        CHECK(c != NULL);
        CHECK_STATUS(vt_result_tile_colors(r, c, n - 1), VT_ERR_BUFFER_TOO_SMALL);
        CHECK_STATUS(vt_result_tile_colors(r, c, n), VT_OK);
        /* The three tiles of every base triangle are adjacent. */
        for (f = 0; f < o.base_triangles; ++f) {
            size_t k;
            for (k = 0; k < 3; ++k) {
                const unsigned char *x = c + 3 * o.base_indices[3 * f + k];
                const unsigned char *y = c + 3 * o.base_indices[3 * f + (k + 1) % 3];
                CHECK(x[0] != y[0] || x[1] != y[1] || x[2] != y[2]);
            }
        }
        free(c);
    }
    CHECK_STATUS(vt_result_run_stats(r, NULL), VT_ERR_NULL_ARGUMENT);
    CHECK_MESSAGE("`out` is NULL");
    CHECK_STATUS(vt_result_run_stats(r, &o.stats), VT_OK);
    return o;
}

static void free_outputs(outputs *o) {
    free(o->vertex_tile);
    free(o->tile_seed);
    free(o->base_indices);
    free(o->base_face_source);
    free(o->retri_indices);
    free(o->retri_face_tile);
    free(o->retri_face_source);
    free(o->base_positions);
    free(o->retri_positions);
    free(o->new_vertex);
    free(o->tile_stats);
}

/* The invariants every result of `m` must satisfy. */
static void check_outputs(const vt_result *r, const mesh *m, const outputs *o,
                          unsigned boundary_loops, unsigned unreferenced) {
    size_t nv = m->vertex_count, nt = m->triangle_count, v, t, f, i;
    size_t referenced = 0, tile_vertices = 0, tile_triangles = 0;
    unsigned char *used = calloc(nv, 1);
    long chi = euler_characteristic(m->indices, nt, nv);
    CHECK(used != NULL);
    for (i = 0; i < 3 * nt; ++i) {
        used[m->indices[i]] = 1;
    }

    CHECK(vt_result_vertex_count(r) == nv);
    CHECK(vt_result_triangle_count(r) == nt);
    CHECK(o->tiles > 0);
    CHECK(o->base_vertices == o->tiles);
    CHECK(o->base_triangles > 0);

    /* Every referenced vertex has a tile; unreferenced ones have none. */
    for (v = 0; v < nv; ++v) {
        referenced += used[v];
        if (used[v]) {
            CHECK(o->vertex_tile[v] < o->tiles);
        } else {
            CHECK(o->vertex_tile[v] == VT_NO_TILE);
        }
    }
    /* Each seed lies in its own tile; base vertex t sits at seed t. */
    for (t = 0; t < o->tiles; ++t) {
        uint32_t s = o->tile_seed[t];
        CHECK(s < nv);
        CHECK(o->vertex_tile[s] == t);
        for (i = 0; i < 3; ++i) {
            CHECK(o->base_positions[3 * t + i] == (double)m->positions[3 * s + i]);
        }
    }
    /* The base mesh: valid triangles over tiles, from input triangles, and
     * of the input's topology. */
    for (f = 0; f < o->base_triangles; ++f) {
        const uint32_t *b = o->base_indices + 3 * f;
        CHECK(b[0] < o->tiles && b[1] < o->tiles && b[2] < o->tiles);
        CHECK(b[0] != b[1] && b[1] != b[2] && b[0] != b[2]);
        CHECK(o->base_face_source[f] < nt);
    }
    CHECK(euler_characteristic(o->base_indices, o->base_triangles, o->tiles) == chi);

    /* The retriangulated mesh starts with the input vertices, unmoved. */
    CHECK(o->retri_vertices >= nv);
    CHECK(o->new_vertices == o->retri_vertices - nv);
    for (v = 0; v < nv; ++v) {
        for (i = 0; i < 3; ++i) {
            CHECK(o->retri_positions[3 * v + i] == (double)m->positions[3 * v + i]);
        }
    }
    for (f = 0; f < o->retri_triangles; ++f) {
        const uint32_t *x = o->retri_indices + 3 * f;
        CHECK(x[0] < o->retri_vertices && x[1] < o->retri_vertices && x[2] < o->retri_vertices);
        CHECK(o->retri_face_tile[f] < o->tiles);
        CHECK(o->retri_face_source[f] < nt);
    }
    CHECK(o->retri_triangles >= nt);
    CHECK(euler_characteristic(o->retri_indices, o->retri_triangles, o->retri_vertices) == chi);
    /* New vertices are where their sources say. */
    for (i = 0; i < o->new_vertices; ++i) {
        const vt_new_vertex *n = o->new_vertex + i;
        const double *p = o->retri_positions + 3 * (nv + i);
        size_t k;
        if (n->kind == VT_NEW_VERTEX_EDGE_MIDPOINT) {
            CHECK(n->a < n->b && n->b < nv);
            for (k = 0; k < 3; ++k) {
                double mid = 0.5 * ((double)m->positions[3 * n->a + k] +
                                    (double)m->positions[3 * n->b + k]);
                CHECK(close_to(p[k], mid));
            }
        } else {
            const uint32_t *c;
            CHECK(n->kind == VT_NEW_VERTEX_FACE_CENTROID);
            CHECK(n->a < nt && n->b == VT_NO_INDEX);
            c = m->indices + 3 * n->a;
            for (k = 0; k < 3; ++k) {
                double centroid = ((double)m->positions[3 * c[0] + k] +
                                   (double)m->positions[3 * c[1] + k] +
                                   (double)m->positions[3 * c[2] + k]) /
                                  3.0;
                CHECK(close_to(p[k], centroid));
            }
        }
    }
    /* Tile statistics add up. */
    for (t = 0; t < o->tiles; ++t) {
        CHECK(o->tile_stats[t].vertices > 0);
        CHECK(isfinite(o->tile_stats[t].perimeter) && o->tile_stats[t].perimeter > 0);
        tile_vertices += o->tile_stats[t].vertices;
        tile_triangles += o->tile_stats[t].triangles;
    }
    CHECK(tile_vertices == referenced);
    CHECK(tile_triangles == o->retri_triangles);
    /* Run statistics. */
    CHECK(o->stats.tiles == o->tiles);
    CHECK(o->stats.components == 1);
    CHECK(o->stats.boundary_loops == boundary_loops);
    CHECK(o->stats.unreferenced_vertices == unreferenced);
    CHECK(o->stats.verified == 1);
    CHECK(o->stats.ms_connectivity >= 0 && o->stats.ms_tiling >= 0);
    CHECK(o->stats.ms_first_check >= 0 && o->stats.ms_first_check <= o->stats.ms_tiling);
    CHECK(o->stats.restarts_first_check <= o->stats.restarts);
    /* The verifier. */
    CHECK_STATUS(vt_result_verify(r, 0.1), VT_OK);
    CHECK(vt_last_error()[0] == '\0');
    CHECK_STATUS(vt_result_verify(r, 0.0), VT_OK);
    CHECK_STATUS(vt_result_verify(r, NAN), VT_ERR_INVALID_ARGUMENT);
    CHECK_MESSAGE("cut_ratio must be in [0, 1), got NaN");
    CHECK_STATUS(vt_result_verify(r, -1.0), VT_ERR_INVALID_ARGUMENT);
    /* The ratios vt_tile refuses, vt_result_verify refuses too. */
    CHECK_STATUS(vt_result_verify(r, 1.0), VT_ERR_INVALID_ARGUMENT);
    CHECK_STATUS(vt_result_verify(r, 5.0), VT_ERR_INVALID_ARGUMENT);
    CHECK_MESSAGE("cut_ratio must be in [0, 1), got 5");
    /* At another ratio than the one it was made with, the failures at that
       ratio are failures, said as such. */
    {
        vt_status s = vt_result_verify(r, 0.9);
        CHECK(s == VT_OK || s == VT_ERR_VERIFICATION_FAILED);
        if (s == VT_ERR_VERIFICATION_FAILED) {
            CHECK_MESSAGE("at cut_ratio 0.9 (the tiling was made with cut_ratio");
        }
    }
    free(used);
}

static int same_u32(const uint32_t *a, const uint32_t *b, size_t n) {
    return n == 0 || memcmp(a, b, n * sizeof(uint32_t)) == 0;
}

/* Two results of the same mesh and options are identical. */
static void check_same(const outputs *a, const outputs *b, size_t vertex_count) {
    CHECK(a->tiles == b->tiles);
    CHECK(a->base_triangles == b->base_triangles);
    CHECK(a->retri_triangles == b->retri_triangles);
    CHECK(same_u32(a->vertex_tile, b->vertex_tile, vertex_count));
    CHECK(same_u32(a->tile_seed, b->tile_seed, a->tiles));
    CHECK(same_u32(a->base_indices, b->base_indices, 3 * a->base_triangles));
    CHECK(same_u32(a->retri_indices, b->retri_indices, 3 * a->retri_triangles));
    CHECK(same_u32(a->retri_face_tile, b->retri_face_tile, a->retri_triangles));
}

static void test_torus(void) {
    mesh m = make_torus(40, 20, 1.0, 0.4);
    size_t nv = m.vertex_count, ni = 3 * m.triangle_count;
    float *p5 = strided_f32(&m, 5);   /* stride 20 */
    double *d3 = strided_f64(&m, 3);  /* stride 0 = 24 */
    double *d4 = strided_f64(&m, 4);  /* stride 32 */
    progress_log seen = {0, 0, 0.0f};
    vt_options opts = vt_options_default();
    vt_result *r = NULL, *r2 = NULL;
    outputs o, o2;

    /* Default options (NULL), tightly packed floats, with progress. */
    CHECK_STATUS(vt_tile(NULL, m.positions, nv, 0, m.indices, ni, on_progress, &seen, &r),
                 VT_OK);
    CHECK(r != NULL);
    CHECK(vt_last_error()[0] == '\0');
    CHECK(seen.calls > 0 && seen.bad == 0);
    o = copy_outputs(r);
    check_outputs(r, &m, &o, 0, 0);
    CHECK(o.base_triangles == 2 * o.tiles); /* a closed torus: V - E + F = 0 */

    /* The same, explicitly: stride 12, seed 0, no progress: identical. */
    CHECK_STATUS(vt_tile(&opts, m.positions, nv, 12, m.indices, ni, NULL, NULL, &r2), VT_OK);
    o2 = copy_outputs(r2);
    check_same(&o, &o2, nv);
    free_outputs(&o2);
    vt_result_free(r2);

    /* Strided floats: identical. */
    CHECK_STATUS(vt_tile(&opts, p5, nv, 5 * sizeof(float), m.indices, ni, NULL, NULL, &r2),
                 VT_OK);
    o2 = copy_outputs(r2);
    check_same(&o, &o2, nv);
    free_outputs(&o2);
    vt_result_free(r2);

    /* The same values as doubles, packed and strided: identical. */
    CHECK_STATUS(vt_tile_f64(&opts, d3, nv, 0, m.indices, ni, NULL, NULL, &r2), VT_OK);
    o2 = copy_outputs(r2);
    check_same(&o, &o2, nv);
    free_outputs(&o2);
    vt_result_free(r2);
    CHECK_STATUS(vt_tile_f64(&opts, d4, nv, 4 * sizeof(double), m.indices, ni, on_progress,
                             &seen, &r2),
                 VT_OK);
    o2 = copy_outputs(r2);
    check_same(&o, &o2, nv);
    free_outputs(&o2);
    vt_result_free(r2);

    /* More tiles on request; another seed is still a valid tiling. */
    opts.target_tiles = 30;
    opts.seed = 12345;
    CHECK_STATUS(vt_tile(&opts, m.positions, nv, 0, m.indices, ni, NULL, NULL, &r2), VT_OK);
    o2 = copy_outputs(r2);
    check_outputs(r2, &m, &o2, 0, 0);
    CHECK(o2.tiles >= 30);
    free_outputs(&o2);
    vt_result_free(r2);

    /* The face-based method: tiles are sets of faces; the vertex tiles are
     * all VT_NO_TILE, the retriangulated mesh is the input. */
    {
        size_t f, i, nf = ni / 3;
        uint32_t *ft = malloc(nf * sizeof *ft);
        CHECK(ft != NULL);
        opts = vt_options_default();
        opts.method = VT_METHOD_FACE;
        CHECK_STATUS(vt_tile(&opts, m.positions, nv, 0, m.indices, ni, NULL, NULL, &r2), VT_OK);
        o2 = copy_outputs(r2);
        CHECK(o2.tiles > 0 && o2.retri_triangles == nf && o2.retri_vertices == nv);
        for (i = 0; i < nv; ++i) {
            CHECK(o2.vertex_tile[i] == VT_NO_TILE);
        }
        CHECK_STATUS(vt_result_face_tiles(r2, ft, nf), VT_OK);
        for (f = 0; f < nf; ++f) {
            CHECK(ft[f] < o2.tiles && ft[f] == o2.retri_face_tile[f]);
        }
        CHECK_STATUS(vt_result_verify(r2, opts.cut_ratio), VT_OK);
        free(ft);
        free_outputs(&o2);
        vt_result_free(r2);
    }
    /* ... and its known failure: a strip one triangle wide (condition (3) at
     * a vertex whose faces are all seeds), where the vertex method works. */
    {
        mesh strip = make_grid(41, 2, 0);
        r2 = NULL;
        opts = vt_options_default();
        opts.method = VT_METHOD_FACE;
        CHECK_STATUS(vt_tile(&opts, strip.positions, strip.vertex_count, 0, strip.indices,
                             3 * strip.triangle_count, NULL, NULL, &r2),
                     VT_ERR_METHOD_FAILED);
        CHECK(r2 == NULL);
        CHECK_MESSAGE("condition (3)");
        opts.method = VT_METHOD_VERTEX;
        CHECK_STATUS(vt_tile(&opts, strip.positions, strip.vertex_count, 0, strip.indices,
                             3 * strip.triangle_count, NULL, NULL, &r2),
                     VT_OK);
        vt_result_free(r2);
        mesh_free(&strip);
    }

    free_outputs(&o);
    vt_result_free(r);
    free(p5);
    free(d3);
    free(d4);
    mesh_free(&m);
}

static void test_open_grid(void) {
    /* 14 x 10 vertices and two unreferenced ones at the end. */
    mesh m = make_grid(14, 10, 2);
    vt_options opts = vt_options_default();
    vt_result *r = NULL;
    outputs o;
    opts.seed = 7;
    CHECK_STATUS(vt_tile(&opts, m.positions, m.vertex_count, 0, m.indices,
                         3 * m.triangle_count, NULL, NULL, &r),
                 VT_OK);
    o = copy_outputs(r);
    check_outputs(r, &m, &o, 1, 2);
    CHECK(o.vertex_tile[m.vertex_count - 1] == VT_NO_TILE);
    CHECK(o.vertex_tile[m.vertex_count - 2] == VT_NO_TILE);
    free_outputs(&o);
    vt_result_free(r);
    mesh_free(&m);
}

/* The parametrization and remesh over the base mesh: counts, every vertex
   placed, no fold, clear errors. */
static void test_remesh(void) {
    mesh m = make_torus(40, 20, 1.0, 0.4);
    size_t nv = m.vertex_count, ni = 3 * m.triangle_count, i;
    vt_result *r = NULL, *rf = NULL;
    vt_remesh *rm = NULL;
    vt_remesh_options ro = vt_remesh_options_default();
    vt_remesh_measures mm;
    vt_options face = vt_options_default();
    size_t base_triangles, rv, rt;
    double *pos;
    uint32_t *idx;
    vt_base_point *bp, *inb;

    CHECK(ro.level == 3 && ro.measure == 1 && ro.max_bytes > 0);
    CHECK_STATUS(vt_tile(NULL, m.positions, nv, 0, m.indices, ni, NULL, NULL, &r), VT_OK);
    base_triangles = vt_result_base_triangle_count(r);
    ro.level = 2;
    CHECK_STATUS(vt_remesh_new(NULL, &ro, &rm), VT_ERR_NULL_ARGUMENT);
    CHECK_STATUS(vt_remesh_new(r, &ro, NULL), VT_ERR_NULL_ARGUMENT);
    CHECK_STATUS(vt_remesh_new(r, &ro, &rm), VT_OK);
    CHECK(rm != NULL);
    rv = vt_remesh_vertex_count(rm);
    rt = vt_remesh_triangle_count(rm);
    CHECK(rt == base_triangles * 16);
    CHECK(rv == rt / 2); /* a closed torus: V - E + F = 0, E = 3F/2 */
    pos = malloc(3 * rv * sizeof *pos);
    idx = malloc(3 * rt * sizeof *idx);
    bp = malloc(rv * sizeof *bp);
    inb = malloc(nv * sizeof *inb);
    CHECK_STATUS(vt_remesh_positions(rm, pos, 3 * rv - 1), VT_ERR_BUFFER_TOO_SMALL);
    CHECK_STATUS(vt_remesh_positions(rm, pos, 3 * rv), VT_OK);
    CHECK_STATUS(vt_remesh_indices(rm, idx, 3 * rt), VT_OK);
    CHECK_STATUS(vt_remesh_base_points(rm, bp, rv), VT_OK);
    CHECK_STATUS(vt_remesh_input_base_points(rm, inb, nv), VT_OK);
    for (i = 0; i < 3 * rv; ++i) {
        CHECK(isfinite(pos[i]) && fabs(pos[i]) < 2.0);
    }
    for (i = 0; i < 3 * rt; ++i) {
        CHECK(idx[i] < rv);
    }
    for (i = 0; i < rv; ++i) {
        CHECK(bp[i].face < base_triangles && bp[i].u >= 0 && bp[i].v >= 0 &&
              bp[i].u + bp[i].v <= 1.0 + 1e-12);
    }
    for (i = 0; i < nv; ++i) {
        CHECK(inb[i].face < base_triangles && inb[i].u >= 0 && inb[i].v >= 0 &&
              inb[i].u + inb[i].v <= 1.0 + 1e-12);
    }
    CHECK_STATUS(vt_remesh_get_measures(rm, &mm), VT_OK);
    CHECK(mm.flipped == 0);
    CHECK(mm.rms > 0 && mm.rms < 0.05 && mm.hausdorff >= mm.rms);
    CHECK(mm.l2_stretch >= 1.0 - 1e-9);
    vt_remesh_free(rm);
    vt_remesh_free(NULL);
    CHECK(vt_remesh_vertex_count(NULL) == 0);

    /* A level that would not fit is refused before allocating. */
    ro.level = 20;
    rm = NULL;
    CHECK_STATUS(vt_remesh_new(r, &ro, &rm), VT_ERR_TOO_LARGE);
    CHECK(rm == NULL);
    CHECK_MESSAGE("vt_remesh_new: remesh level 20 is too large");
    ro.level = 1;
    ro.measure = 7;
    CHECK_STATUS(vt_remesh_new(r, &ro, &rm), VT_ERR_INVALID_ARGUMENT);

    /* The face-based tiling has no parametrization. */
    face.method = VT_METHOD_FACE;
    if (vt_tile(&face, m.positions, nv, 0, m.indices, ni, NULL, NULL, &rf) == VT_OK) {
        CHECK_STATUS(vt_remesh_new(rf, NULL, &rm), VT_ERR_UNSUPPORTED);
        CHECK(rm == NULL);
    }

    free(pos);
    free(idx);
    free(bp);
    free(inb);
    vt_result_free(rf);
    vt_result_free(r);
    mesh_free(&m);
}

static void section_tiling(void) {
    test_torus();
    test_open_grid();
    test_remesh();
}

/* ------------------------------------------------------------------------ */

int main(int argc, char **argv) {
    static const struct {
        const char *name;
        void (*run)(void);
    } sections[] = {
        {"arguments", section_arguments},
        {"mesh_errors", section_mesh_errors},
        {"tiling", section_tiling},
    };
    const size_t count = sizeof sections / sizeof sections[0];
    size_t s;
    int a;
    if (argc < 2) {
        for (s = 0; s < count; ++s) {
            sections[s].run();
            printf("%s: ok\n", sections[s].name);
        }
    }
    for (a = 1; a < argc; ++a) {
        for (s = 0; s < count && strcmp(argv[a], sections[s].name) != 0; ++s) {
        }
        if (s == count) {
            fprintf(stderr, "unknown section %s (arguments, mesh_errors, tiling)\n", argv[a]);
            return 2;
        }
        sections[s].run();
        printf("%s: ok\n", sections[s].name);
    }
    printf("c_api_test: %lu passed, 0 failed\n", checks_done);
    return 0;
}
