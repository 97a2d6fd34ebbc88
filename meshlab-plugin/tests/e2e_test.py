#!/usr/bin/env python3
"""End-to-end tests of vtile's MeshLab plugin, run by ctest.

The plugin is installed (cmake --install) into a private prefix next to copies
of MeshLab's executables and links to the system's plugins, so that the
private MeshLab loads this build of it and the system stays untouched. Each
case then runs an .mlx script on a mesh and checks what was saved. The front
end: with MeshLab 2020.09 its meshlabserver under xvfb-run; with MeshLab
2022.02, which has no meshlabserver, meshlab_runner (meshlab_runner.cpp: the
same arguments, built against that MeshLab's libmeshlab-common). Checked:

- every input vertex has its tile in its quality (-1 for a vertex in no
  triangle) and a colour, and both agree with the `vtile` command line's on
  the same mesh, seed and options;
- the retriangulated and base-mesh layers are written, agree with the command
  line's, and are valid (indices in range, edge-manifold, same Euler
  characteristic as the input, colours those of the tiles);
- Vertex-based Voronoi Remeshing adds one layer, the remesh: F_base * 4^Level
  triangles (F_base from the command line's base mesh with the same
  parameters), the command line's remesh triangles, a manifold with the
  input's Euler characteristic, boundary loops and components; the input
  layer stays current and unchanged;
- bad input makes the filter fail cleanly: the front end reports the failure
  (exit status 255, never a signal), its log names the problem and points to
  MeshLab's Cleaning and Repairing filters, and nothing is saved.

Usage (see CMakeLists.txt):
  e2e_test.py [paths] prefix          set up the private prefix
  e2e_test.py [paths] dump            the filter and its parameters are listed
  e2e_test.py [paths] case NAME       one case of CASES
Exit status 77 means skipped (a ../shared mesh is absent).
"""

import argparse
import json
import math
import os
import shutil
import struct
import subprocess
import sys

SKIP = 77
FILTER = "Vertex-based Voronoi Tiling"
REMESH_FILTER = "Vertex-based Voronoi Remeshing"
METHODS = ["vertex-based", "face-based (Eck et al.)"]
GREY = (128, 128, 128)


class Failure(Exception):
    pass


def check(cond, msg):
    if not cond:
        raise Failure(msg)


# ---------------------------------------------------------------------------
# PLY files (ascii and binary_little_endian), without numpy.

PLY_TYPES = {
    "char": "b", "int8": "b", "uchar": "B", "uint8": "B",
    "short": "h", "int16": "h", "ushort": "H", "uint16": "H",
    "int": "i", "int32": "i", "uint": "I", "uint32": "I",
    "float": "f", "float32": "f", "double": "d", "float64": "d",
}


class Element:
    def __init__(self, name, count):
        self.name, self.count = name, count
        self.props = []  # (name, type, list count type or None)
        self.data = {}   # name -> list of values (lists for list properties)


def read_ply(path):
    with open(path, "rb") as f:
        raw = f.read()
    end = raw.index(b"end_header")
    end = raw.index(b"\n", end) + 1
    header = raw[:end].decode("ascii").splitlines()
    check(header[0].strip() == "ply", f"{path}: not a PLY file")
    fmt, elements = None, []
    for line in header[1:]:
        w = line.split()
        if not w or w[0] in ("comment", "obj_info", "end_header"):
            continue
        if w[0] == "format":
            fmt = w[1]
        elif w[0] == "element":
            elements.append(Element(w[1], int(w[2])))
        elif w[0] == "property":
            if w[1] == "list":
                elements[-1].props.append((w[4], w[3], w[2]))
            else:
                elements[-1].props.append((w[2], w[1], None))
    check(fmt in ("ascii", "binary_little_endian"), f"{path}: unsupported PLY format {fmt}")
    body = raw[end:]
    if fmt == "ascii":
        tokens = body.split()
        pos = 0
        for el in elements:
            cols = {p[0]: [] for p in el.props}
            for _ in range(el.count):
                for name, typ, ltyp in el.props:
                    conv = float if PLY_TYPES[typ] in "fd" else int
                    if ltyp is None:
                        cols[name].append(conv(tokens[pos]))
                        pos += 1
                    else:
                        n = int(tokens[pos])
                        cols[name].append([conv(t) for t in tokens[pos + 1:pos + 1 + n]])
                        pos += 1 + n
            el.data = cols
    else:
        pos = 0
        for el in elements:
            cols = {p[0]: [] for p in el.props}
            if all(p[2] is None for p in el.props):
                # Fixed-size records: unpack them all at once.
                rec = struct.Struct("<" + "".join(PLY_TYPES[p[1]] for p in el.props))
                n = rec.size * el.count
                rows = rec.iter_unpack(body[pos:pos + n])
                pos += n
                for row in rows:
                    for (name, _, _), v in zip(el.props, row):
                        cols[name].append(v)
            else:
                for _ in range(el.count):
                    for name, typ, ltyp in el.props:
                        if ltyp is None:
                            s = struct.Struct("<" + PLY_TYPES[typ])
                            cols[name].append(s.unpack_from(body, pos)[0])
                            pos += s.size
                        else:
                            cs = struct.Struct("<" + PLY_TYPES[ltyp])
                            n = cs.unpack_from(body, pos)[0]
                            pos += cs.size
                            s = struct.Struct("<%d%s" % (n, PLY_TYPES[typ]))
                            cols[name].append(list(s.unpack_from(body, pos)))
                            pos += s.size
            el.data = cols
    return {el.name: el for el in elements}


class Mesh:
    """Positions and triangles, read from a PLY file or generated."""

    def __init__(self, positions, faces):
        self.positions = positions  # list of (x, y, z)
        self.faces = faces          # list of (a, b, c)

    @staticmethod
    def from_ply(ply):
        v, f = ply["vertex"].data, ply.get("face")
        positions = list(zip(v["x"], v["y"], v["z"]))
        faces = []
        if f is not None:
            key = "vertex_indices" if "vertex_indices" in f.data else "vertex_index"
            faces = [tuple(c) for c in f.data[key]]
        return Mesh(positions, faces)


def read_obj(path):
    """Vertices and faces (fans for polygons) of an OBJ file."""
    pos, faces = [], []
    with open(path) as f:
        for line in f:
            w = line.split()
            if not w:
                continue
            if w[0] == "v":
                pos.append(tuple(f32(float(x)) for x in w[1:4]))
            elif w[0] == "f":
                c = [int(t.split("/")[0]) for t in w[1:]]
                c = [k - 1 if k > 0 else len(pos) + k for k in c]
                faces += [(c[0], c[i], c[i + 1]) for i in range(1, len(c) - 1)]
    return Mesh(pos, faces)


def f32(x):
    return struct.unpack("<f", struct.pack("<f", x))[0]


def write_ply(path, mesh):
    """Binary little-endian PLY with float positions (as MeshLab stores them)."""
    with open(path, "wb") as f:
        f.write(("ply\nformat binary_little_endian 1.0\ncomment vtile MeshLab e2e test\n"
                 f"element vertex {len(mesh.positions)}\n"
                 "property float x\nproperty float y\nproperty float z\n"
                 f"element face {len(mesh.faces)}\n"
                 "property list uchar int vertex_indices\nend_header\n").encode("ascii"))
        for p in mesh.positions:
            f.write(struct.pack("<3f", *p))
        for t in mesh.faces:
            f.write(struct.pack("<B3i", 3, *t))


# ---------------------------------------------------------------------------
# Generated meshes (float32 coordinates from the start).

def torus(nu=40, nv=16, big=1.0, small=0.35):
    pos = []
    for i in range(nu):
        for j in range(nv):
            u, v = 2 * math.pi * i / nu, 2 * math.pi * j / nv
            rr = big + small * math.cos(v)
            pos.append((f32(rr * math.cos(u)), f32(rr * math.sin(u)), f32(small * math.sin(v))))
    faces = []
    for i in range(nu):
        for j in range(nv):
            a, b = i * nv + j, ((i + 1) % nu) * nv + j
            c, d = ((i + 1) % nu) * nv + (j + 1) % nv, i * nv + (j + 1) % nv
            faces += [(a, b, c), (a, c, d)]
    return Mesh(pos, faces)


def strip(n=30):
    """A flat strip one triangle wide (two rows of vertices)."""
    pos = [(f32(float(i)), f32(float(j)), 0.0) for i in range(n + 1) for j in range(2)]
    faces = []
    for i in range(n):
        a, b, c, d = 2 * i, 2 * i + 2, 2 * i + 3, 2 * i + 1
        faces += [(a, b, c), (a, c, d)]
    return Mesh(pos, faces)


def tube(nu=36, nv=20, radius=0.5, height=3.0):
    """An open, slightly twisted cylinder: genus 0, two boundary loops."""
    pos = []
    for j in range(nv + 1):
        for i in range(nu):
            u = 2 * math.pi * i / nu + 0.8 * j / nv
            r = radius * (1.0 + 0.3 * math.sin(math.pi * j / nv))
            pos.append((f32(r * math.cos(u)), f32(r * math.sin(u)), f32(height * j / nv)))
    faces = []
    for j in range(nv):
        for i in range(nu):
            a, b = j * nu + i, j * nu + (i + 1) % nu
            c, d = (j + 1) * nu + (i + 1) % nu, (j + 1) * nu + i
            faces += [(a, b, c), (a, c, d)]
    return Mesh(pos, faces)


def with_isolated_vertices(mesh, every=97):
    """`mesh` with a vertex in no triangle inserted after every `every` vertices."""
    pos, remap = [], []
    for i, p in enumerate(mesh.positions):
        if i % every == every - 1:
            pos.append((f32(5.0 + i), f32(-1.0), f32(0.5)))
        remap.append(len(pos))
        pos.append(p)
    return Mesh(pos, [tuple(remap[k] for k in t) for t in mesh.faces])


def with_duplicate_face(mesh, which=10):
    return Mesh(mesh.positions, mesh.faces + [mesh.faces[which]])


def non_manifold_edge():
    """A torus with a fin: a third triangle on one of its edges."""
    m = torus(24, 10)
    a, b, _ = m.faces[0]
    m.positions.append((f32(0.0), f32(0.0), f32(2.0)))
    m.faces.append((a, b, len(m.positions) - 1))
    return m


def non_manifold_vertex():
    """Two tori touching at one vertex (a bow tie of two fans)."""
    m1, m2 = torus(24, 10), torus(24, 10)
    n = len(m1.positions)
    # The second torus turned half a turn about the z axis through vertex 0
    # of the first, its vertex 0 glued onto that one.
    off = m1.positions[0]
    p2 = [(f32(2 * off[0] - x), f32(2 * off[1] - y), z) for (x, y, z) in m2.positions]
    remap = [0] + [n + k - 1 for k in range(1, len(p2))]
    return Mesh(m1.positions + p2[1:],
                m1.faces + [tuple(remap[k] for k in t) for t in m2.faces])


def point_cloud():
    return Mesh(torus(12, 6).positions, [])


# ---------------------------------------------------------------------------
# Cases. `mesh` is a generator or ("shared", file name); `before` lists
# MeshLab filters the script runs first (2020.09's names, see BEFORE_2022); `log` is text the log must contain;
# `expect` is text the error message must contain (bad input); `face` marks
# the face-based method's case.

def params(target=0, seed=0, cut=0.1, method=0, color=True, retri=True, base=True):
    return dict(TargetTiles=target, Seed=seed, CutRatio=cut, Method=method,
                ColorInput=color, AddRetriangulated=retri, AddBaseMesh=base)


def remesh_params(target=0, seed=0, cut=0.1, level=3):
    return dict(TargetTiles=target, Seed=seed, CutRatio=cut, Level=level)


CASES = {
    # Good input.
    "torus": dict(mesh=torus, params=params(seed=7)),
    "tube_target_tiles": dict(mesh=tube, params=params(target=14, seed=3, cut=0.2)),
    "isolated_vertices": dict(mesh=lambda: with_isolated_vertices(torus()), params=params(seed=1)),
    # Deleted vertices and faces in MeshLab's mesh: the script first removes a
    # duplicate face and the vertices in no triangle, which MeshLab only marks
    # deleted (meshlabserver compacts nothing between filters).
    "deleted_elements": dict(mesh=lambda: with_duplicate_face(with_isolated_vertices(tube())),
                             before=["Remove Duplicate Faces", "Remove Unreferenced Vertices"],
                             log=["Skipped 7 deleted vertices and 1 deleted faces"],
                             params=params(seed=5)),
    # The repairs the error messages suggest make the bad meshes below tileable.
    "repaired_non_manifold_edge": dict(mesh=lambda: non_manifold_edge(),
                                       before=["Repair non Manifold Edges by removing faces"],
                                       params=params(seed=6)),
    "repaired_non_manifold_vertex": dict(mesh=lambda: non_manifold_vertex(),
                                         before=["Repair non Manifold Vertices by splitting"],
                                         params=params(seed=6)),
    "no_layers": dict(mesh=torus, params=params(seed=2, retri=False, base=False)),
    "shared_mechpart_coarse": dict(mesh=("shared", "hoppe_mechpart_coarse.ply"), params=params()),
    "shared_bunny": dict(mesh=("shared", "stanford_bun_zipper.ply"), params=params(seed=11)),
    "shared_moebius": dict(mesh=("shared", "gc_moebius_tri.off"), params=params(seed=4)),
    # Bad input: the filter fails, MeshLab reports it.
    "bad_non_manifold_edge": dict(mesh=non_manifold_edge, params=params(),
                                  expect=["cannot be tiled", "non-manifold edge (",
                                          "Cleaning and Repairing", "Repair non Manifold Edges"]),
    "bad_non_manifold_vertex": dict(mesh=non_manifold_vertex, params=params(),
                                    expect=["non-manifold vertex", "Cleaning and Repairing",
                                            "Repair non Manifold Vertices"]),
    "bad_duplicate_face": dict(mesh=lambda: with_duplicate_face(torus()), params=params(),
                               expect=["duplicate", "Remove Duplicate Faces"]),
    "bad_point_cloud": dict(mesh=point_cloud, params=params(),
                            expect=["cannot be tiled", "0 triangles", "point cloud"]),
    # The face-based method: a clean "not implemented" while the core does
    # not have it, the command line's result once it does (see check_face).
    "face_method": dict(mesh=torus, params=params(method=1), face=True),
    # A strip one triangle wide: the face-based method's known failure.
    "bad_face_method_strip": dict(mesh=lambda: strip(), params=params(method=1),
                                  expect=["condition (3)", "vertex-based"]),
    "bad_negative_seed": dict(mesh=torus, params=params(seed=-3),
                              expect=["Seed", "0 or more"]),
    "bad_shared_hourglass": dict(mesh=("shared", "gc_hourglass_ico.obj"), params=params(),
                                 expect=["non-manifold vertex", "Cleaning and Repairing"]),
    "bad_shared_vierbein": dict(mesh=("shared", "gc_triple_vierbein.obj"), params=params(),
                                expect=["non-manifold edge", "Cleaning and Repairing"]),
    # Vertex-based Voronoi Remeshing (filter=REMESH_FILTER).
    "remesh_torus": dict(mesh=torus, filter=REMESH_FILTER, params=remesh_params(seed=7)),
    "remesh_tube_level2": dict(mesh=tube, filter=REMESH_FILTER,
                               params=remesh_params(target=14, seed=3, cut=0.2, level=2)),
    "remesh_isolated_vertices": dict(mesh=lambda: with_isolated_vertices(torus()),
                                     filter=REMESH_FILTER, params=remesh_params(seed=1, level=1)),
    "remesh_shared_moebius": dict(mesh=("shared", "gc_moebius_tri.off"), filter=REMESH_FILTER,
                                  params=remesh_params(seed=4, level=2)),
    "bad_remesh_level_too_large": dict(mesh=torus, filter=REMESH_FILTER,
                                       params=remesh_params(level=20),
                                       expect=["Level 20 would not fit in memory",
                                               "remesh level 20 is too large",
                                               "choose a lower level"]),
    "bad_remesh_level_zero": dict(mesh=torus, filter=REMESH_FILTER, params=remesh_params(level=0),
                                  expect=["Level is 0", "1 or more"]),
    "bad_remesh_non_manifold_edge": dict(mesh=non_manifold_edge, filter=REMESH_FILTER,
                                         params=remesh_params(),
                                         expect=["cannot be tiled", "non-manifold edge (",
                                                 "Cleaning and Repairing",
                                                 "Repair non Manifold Edges"]),
    "bad_remesh_point_cloud": dict(mesh=point_cloud, filter=REMESH_FILTER,
                                   params=remesh_params(), expect=["point cloud"]),
}


# MeshLab 2022.02 merged the two repairs of non-manifold edges into one
# filter (its default method removes faces).
BEFORE_2022 = {"Repair non Manifold Edges by removing faces": "Repair non Manifold Edges"}


def mlx(a, case):
    lines = ["<!DOCTYPE FilterScript>", "<FilterScript>"]
    for name in case.get("before", []):
        if a.meshlab_version.startswith("2022."):
            name = BEFORE_2022.get(name, name)
        lines.append(f' <filter name="{name}"/>')
    lines.append(f' <filter name="{case.get("filter", FILTER)}">')
    for name, value in case["params"].items():
        if isinstance(value, bool):
            lines.append(f'  <Param type="RichBool" value="{str(value).lower()}" name="{name}"/>')
        elif name == "Method":
            # A RichEnum in a script needs its values too.
            vals = " ".join(f'enum_val{i}="{v}"' for i, v in enumerate(METHODS))
            lines.append(f'  <Param type="RichEnum" value="{value}" name="{name}" '
                         f'enum_cardinality="{len(METHODS)}" {vals}/>')
        elif isinstance(value, float):
            lines.append(f'  <Param type="RichFloat" value="{value!r}" name="{name}"/>')
        else:
            lines.append(f'  <Param type="RichInt" value="{value}" name="{name}"/>')
    lines += [" </filter>", "</FilterScript>", ""]
    return "\n".join(lines)


# ---------------------------------------------------------------------------
# Running MeshLab and the command line.

PLUGIN_SUBDIR = os.path.join("lib", "x86_64-linux-gnu", "meshlab", "plugins")


def plugin_dir(a):
    return os.path.join(a.prefix, PLUGIN_SUBDIR)


def setup_prefix(a):
    """The private prefix P: the plugin installed by cmake --install, copies of
    MeshLab's executables in P/bin (MeshLab finds its plugins from its real
    path), links to libmeshlab-common.so and to every system plugin. The
    runner (2022.02) is given P's plugin folder."""
    p = a.prefix
    if os.path.exists(p):
        shutil.rmtree(p)
    subprocess.run([a.cmake, "--install", a.build_dir, "--prefix", p], check=True)
    plugin = os.path.join(p, PLUGIN_SUBDIR, "libfilter_vtile.so")
    check(os.path.isfile(plugin), f"cmake --install did not put the plugin in {plugin}")
    os.makedirs(os.path.join(p, "bin"), exist_ok=True)
    for exe in (a.meshlabserver, a.meshlab):
        if exe:
            shutil.copy2(exe, os.path.join(p, "bin", os.path.basename(exe)))
    # Upstream MeshLab 2022.02 looks in <exe>/../lib/meshlab/plugins.
    os.makedirs(os.path.join(p, "lib", "meshlab"), exist_ok=True)
    os.symlink(os.path.join("..", "x86_64-linux-gnu", "meshlab", "plugins"),
               os.path.join(p, "lib", "meshlab", "plugins"))
    sysdir = os.path.dirname(os.path.realpath(a.meshlab_common))
    os.symlink(os.path.realpath(a.meshlab_common),
               os.path.join(p, "lib", "x86_64-linux-gnu", "meshlab", "libmeshlab-common.so"))
    sysplugins = os.path.join(sysdir, "plugins")
    n = 0
    for name in sorted(os.listdir(sysplugins)):
        if name.endswith(".so") and name != "libfilter_vtile.so":
            os.symlink(os.path.join(sysplugins, name), os.path.join(p, PLUGIN_SUBDIR, name))
            n += 1
    print(f"private MeshLab prefix {p}: the plugin and {n} system plugins")


def run_meshlab(a, args, log_path):
    """Runs the front end (meshlabserver, or the runner for 2022.02) with
    meshlabserver's arguments; returns its exit status and its output."""
    env = dict(os.environ)
    env["XDG_CONFIG_HOME"] = os.path.join(a.work, "xdg-config")  # MeshLab's settings
    if a.runner:
        env["QT_QPA_PLATFORM"] = "offscreen"  # the runner needs no X server
        cmd = [a.runner, "--plugins", plugin_dir(a)] + args
    else:
        cmd = [a.xvfb_run, "-a", "-s", "-screen 0 1024x768x24",
               os.path.join(a.prefix, "bin", "meshlabserver")] + args
    print("$ " + " ".join(cmd), flush=True)
    with open(log_path, "w") as log:
        r = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT, env=env, timeout=300)
    with open(log_path, errors="replace") as log:
        text = log.read()
    return r.returncode, text


def run_cli(a, mesh_path, out_dir, p):
    cmd = [a.cli, mesh_path, "-o", out_dir, "--seed", str(p["Seed"]),
           "--tiles", str(p["TargetTiles"]), "--cut-ratio", repr(p["CutRatio"]), "--quiet"]
    print("$ " + " ".join(cmd), flush=True)
    subprocess.run(cmd, check=True, timeout=300)
    with open(os.path.join(out_dir, "report.json")) as f:
        report = json.load(f)
    return (read_ply(os.path.join(out_dir, "tiles.ply")),
            read_ply(os.path.join(out_dir, "retriangulated.ply")),
            read_ply(os.path.join(out_dir, "base.ply")), report)


# ---------------------------------------------------------------------------
# Checks.

def edges_of(faces):
    count = {}
    for t in faces:
        for i in range(3):
            e = tuple(sorted((t[i], t[(i + 1) % 3])))
            count[e] = count.get(e, 0) + 1
    return count


def euler(mesh):
    used = {v for t in mesh.faces for v in t}
    return len(used) - len(edges_of(mesh.faces)) + len(mesh.faces)


def check_valid_mesh(what, mesh):
    n = len(mesh.positions)
    check(len(mesh.faces) > 0, f"{what}: no faces")
    for t in mesh.faces:
        check(len(t) == 3 and all(0 <= k < n for k in t) and len(set(t)) == 3,
              f"{what}: bad triangle {t} ({n} vertices)")
    worst = max(edges_of(mesh.faces).values())
    check(worst <= 2, f"{what}: an edge lies in {worst} triangles")


def colour(el, i):
    d = el.data
    return (d["red"][i], d["green"][i], d["blue"][i])


def check_good(a, name, case, work, in_path, expected_input):
    p = case["params"]
    outs = {k: os.path.join(work, f"out_{k}.ply") for k in ("input", "retri", "base", "extra")}
    # The current layer (-o without -l), then the added layers by position,
    # then one position more, which must not exist.
    args = ["-i", in_path, "-o", outs["input"], "-m", "vc", "vq"]
    layer = 1
    if p["AddRetriangulated"]:
        args += ["-o", outs["retri"], "-l", str(layer), "-m", "fc", "fq"]
        layer += 1
    if p["AddBaseMesh"]:
        args += ["-o", outs["base"], "-l", str(layer), "-m", "vc", "vq"]
        layer += 1
    args += ["-o", outs["extra"], "-l", str(layer)]
    args += ["-s", os.path.join(work, "script.mlx")]
    rc, log = run_meshlab(a, args, os.path.join(work, "meshlabserver.log"))
    check(rc == 0, f"{front(a)} failed (exit status {rc}); log:\n{log}")
    check("Vertex-based Voronoi Tiling: " in log, "the filter's statistics are not in the log")
    check(not os.path.exists(outs["extra"]), "the filter added more layers than asked for")
    for text in case.get("log", []):
        check(text in log, f"the log lacks {text!r}:\n{log}")

    # The current layer (saved by -o without -l) is still the input.
    ply = read_ply(outs["input"])
    mesh = Mesh.from_ply(ply)
    vert = ply["vertex"]
    n = len(mesh.positions)
    for prop in ("red", "green", "blue", "quality"):
        check(prop in vert.data, f"input layer saved without vertex {prop}")
    if expected_input is not None:
        check(mesh.positions == expected_input.positions and mesh.faces == expected_input.faces,
              "the saved input layer is not the input mesh (the current layer changed?)")

    # Every vertex: quality = tile id (or -1 in no triangle) and a colour.
    used = {v for t in mesh.faces for v in t}
    quality = vert.data["quality"]
    tiles = []
    for i, q in enumerate(quality):
        check(q == int(q), f"vertex {i}: quality {q} is not a tile id")
        t = int(q)
        if i in used:
            check(t >= 0, f"vertex {i} lies in a triangle but has no tile (quality {q})")
        else:
            check(t == -1 and colour(vert, i) == GREY,
                  f"vertex {i} lies in no triangle: quality {q}, colour {colour(vert, i)}")
        tiles.append(t)
    ntiles = max(tiles) + 1
    check(set(t for t in tiles if t >= 0) == set(range(ntiles)), "tile ids are not 0..T-1")
    tile_colour = {}
    for i, t in enumerate(tiles):
        if t >= 0:
            c = tile_colour.setdefault(t, colour(vert, i))
            check(c == colour(vert, i), f"tile {t} has two colours")
    for (u, v) in edges_of(mesh.faces):
        if tiles[u] != tiles[v]:
            check(tile_colour[tiles[u]] != tile_colour[tiles[v]],
                  f"adjacent tiles {tiles[u]} and {tiles[v]} have the same colour")

    # The command line on the same mesh (MeshLab's float positions: for a
    # generated mesh the input file itself, else the mesh MeshLab saved).
    cli_in = in_path if expected_input is not None else outs["input"]
    ctiles, cretri, cbase, report = run_cli(a, cli_in, os.path.join(work, "cli"), p)
    check(report["verification"]["ok"], "the command line's result is not verified")
    check(report["tiles"] == ntiles, f"{ntiles} tiles in MeshLab, {report['tiles']} by the CLI")
    cv = ctiles["vertex"]
    check(len(cv.data["tile"]) == n, "the CLI read another number of vertices")
    diff = [i for i in range(n) if cv.data["tile"][i] != tiles[i]]
    check(not diff, f"{len(diff)} vertices have another tile than the CLI's, "
                    f"e.g. vertex {diff[:1]}")
    diff = [i for i in range(n) if colour(cv, i) != colour(vert, i)]
    check(not diff, f"{len(diff)} vertices have another colour than the CLI's")
    print(f"input layer: {n} vertices, {ntiles} tiles, same as the CLI")

    if p["AddRetriangulated"]:
        rply = read_ply(outs["retri"])
        rmesh = Mesh.from_ply(rply)
        check_valid_mesh("retriangulated layer", rmesh)
        cmesh = Mesh.from_ply(cretri)
        check(len(rmesh.positions) == len(cmesh.positions) and rmesh.faces == cmesh.faces,
              "the retriangulated layer differs from the CLI's")
        check(rmesh.positions[:n] == mesh.positions,
              "the retriangulated layer does not start with the input vertices")
        f = rply["face"].data
        check("quality" in f and "red" in f, "retriangulated layer saved without face quality/colour")
        ct = cretri["face"].data["tile"]
        for k, q in enumerate(f["quality"]):
            check(q == ct[k], f"retriangulated face {k}: quality {q}, CLI tile {ct[k]}")
            check((f["red"][k], f["green"][k], f["blue"][k]) == tile_colour[int(q)],
                  f"retriangulated face {k} is not coloured as its tile {int(q)}")
        check(set(int(q) for q in f["quality"]) == set(range(ntiles)), "a tile has no face")
        check(euler(rmesh) == euler(mesh), "the retriangulated layer has another Euler characteristic")
        print(f"retriangulated layer: {len(rmesh.positions)} vertices, {len(rmesh.faces)} faces")

    if p["AddBaseMesh"]:
        bply = read_ply(outs["base"])
        bmesh = Mesh.from_ply(bply)
        check_valid_mesh("base mesh layer", bmesh)
        cmesh = Mesh.from_ply(cbase)
        check(len(bmesh.positions) == ntiles, f"base mesh: {len(bmesh.positions)} vertices, {ntiles} tiles")
        check(bmesh.faces == cmesh.faces, "the base mesh's triangles differ from the CLI's")
        for k, (pm, pc) in enumerate(zip(bmesh.positions, cmesh.positions)):
            check(all(abs(x - y) <= 1e-6 * (1 + abs(y)) for x, y in zip(pm, pc)),
                  f"base vertex {k}: {pm} in MeshLab, {pc} by the CLI")
        bv = bply["vertex"].data
        check(bv["quality"] == [float(t) for t in range(ntiles)], "base vertex quality is not the tile")
        for t in range(ntiles):
            check(colour(bply["vertex"], t) == tile_colour[t], f"base vertex {t} not coloured as its tile")
        check(euler(bmesh) == euler(mesh), "the base mesh has another Euler characteristic")
        print(f"base mesh layer: {len(bmesh.positions)} vertices, {len(bmesh.faces)} faces")


def boundary_loops(faces):
    """The number of boundary loops: cycles of edges in one triangle."""
    nxt = {}
    for (u, v), n in edges_of(faces).items():
        if n == 1:
            nxt.setdefault(u, []).append(v)
            nxt.setdefault(v, []).append(u)
    seen, loops = set(), 0
    for start in nxt:
        if start in seen:
            continue
        loops += 1
        stack = [start]
        while stack:
            x = stack.pop()
            if x not in seen:
                seen.add(x)
                stack += nxt[x]
    return loops


def components(faces):
    parent = {}

    def find(x):
        while parent.setdefault(x, x) != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x
    for t in faces:
        for k in t[1:]:
            parent[find(k)] = find(t[0])
    return len({find(v) for t in faces for v in t})


def non_manifold_vertices(faces):
    """Vertices whose triangles do not form one fan (joined through edges)."""
    around = {}
    for t in faces:
        for i in range(3):
            around.setdefault(t[i], []).append((t[(i + 1) % 3], t[(i + 2) % 3]))
    bad = []
    for v, opp in around.items():
        parent = {}

        def find(x):
            while parent.setdefault(x, x) != x:
                x = parent[x]
            return x
        for b, c in opp:
            parent[find(b)] = find(c)
        if len({find(b) for b, _ in opp}) != 1:
            bad.append(v)
    return bad


def orientable(faces):
    """Whether the triangles can be oriented consistently (each component)."""
    by_edge = {}
    for k, t in enumerate(faces):
        for i in range(3):
            by_edge.setdefault(tuple(sorted((t[i], t[(i + 1) % 3]))), []).append(k)
    sign = [0] * len(faces)

    def same_way(k, u, v):  # +1 if triangle k has the directed edge u -> v
        t = faces[k]
        return 1 if any(t[i] == u and t[(i + 1) % 3] == v for i in range(3)) else -1
    for start in range(len(faces)):
        if sign[start]:
            continue
        sign[start] = 1
        stack = [start]
        while stack:
            k = stack.pop()
            t = faces[k]
            for i in range(3):
                u, v = t[i], t[(i + 1) % 3]
                for n in by_edge[tuple(sorted((u, v)))]:
                    if n == k:
                        continue
                    # Consistent when the neighbour runs the edge the other way.
                    want = -sign[k] * same_way(k, u, v) * same_way(n, u, v)
                    if sign[n] == 0:
                        sign[n] = want
                        stack.append(n)
                    elif sign[n] != want:
                        return False
    return True


def check_remesh(a, name, case, work, in_path, expected_input):
    """Vertex-based Voronoi Remeshing: one layer, the remesh, with the
    input's topology and the command line's triangles."""
    p = case["params"]
    outs = {k: os.path.join(work, f"out_{k}.ply") for k in ("input", "remesh", "extra")}
    args = ["-i", in_path, "-o", outs["input"], "-o", outs["remesh"], "-l", "1", "-m", "fq",
            "-o", outs["extra"], "-l", "2", "-s", os.path.join(work, "script.mlx")]
    rc, log = run_meshlab(a, args, os.path.join(work, "meshlabserver.log"))
    check(rc == 0, f"{front(a)} failed (exit status {rc}); log:\n{log}")
    check(f"{REMESH_FILTER}: " in log, "the filter's statistics are not in the log")
    check("Subdivision remesh layer (level " in log and " 0 flipped parameter triangles" in log,
          f"the remesh's statistics are not in the log:\n{log}")
    check(not os.path.exists(outs["extra"]), "the filter added more than one layer")
    mesh = Mesh.from_ply(read_ply(outs["input"]))
    if expected_input is not None:
        check(mesh.positions == expected_input.positions and mesh.faces == expected_input.faces,
              "the saved input layer is not the input mesh (the current layer changed?)")
    rply = read_ply(outs["remesh"])
    rmesh = Mesh.from_ply(rply)
    check_valid_mesh("remesh layer", rmesh)
    bad = non_manifold_vertices(rmesh.faces)
    check(not bad, f"remesh layer: {len(bad)} non-manifold vertices, e.g. {bad[0] if bad else ''}")
    check(len({v for t in rmesh.faces for v in t}) == len(rmesh.positions),
          "remesh layer: a vertex in no triangle")
    for what, f in (("Euler characteristic", euler), ("boundary loops", lambda m: boundary_loops(m.faces)),
                    ("components", lambda m: components(m.faces)),
                    ("orientability", lambda m: orientable(m.faces))):
        check(f(rmesh) == f(mesh), f"remesh layer: {what} {f(rmesh)}, the input's {f(mesh)}")

    # F_base from the command line's base mesh, and its remesh.
    cli_in = in_path if expected_input is not None else outs["input"]
    cli_out = os.path.join(work, "cli")
    cmd = [a.cli, cli_in, "-o", cli_out, "--seed", str(p["Seed"]), "--tiles",
           str(p["TargetTiles"]), "--cut-ratio", repr(p["CutRatio"]), "--remesh-level",
           str(p["Level"]), "--quiet"]
    print("$ " + " ".join(cmd), flush=True)
    subprocess.run(cmd, check=True, timeout=300)
    f_base = len(Mesh.from_ply(read_ply(os.path.join(cli_out, "base.ply"))).faces)
    want = f_base * 4 ** p["Level"]
    check(len(rmesh.faces) == want,
          f"remesh layer: {len(rmesh.faces)} triangles, F_base * 4^{p['Level']} = {want}")
    cremesh = Mesh.from_ply(read_ply(os.path.join(cli_out, "remesh.ply")))
    check(rmesh.faces == cremesh.faces and len(rmesh.positions) == len(cremesh.positions),
          "the remesh layer's triangles differ from the command line's remesh.ply")
    worst = max(abs(x - y) for pm, pc in zip(rmesh.positions, cremesh.positions)
                for x, y in zip(pm, pc))
    check(worst <= 1e-5, f"remesh positions differ from the command line's by {worst}")
    quality = rply["face"].data.get("quality")
    check(quality is not None, "remesh layer saved without face quality")
    per = 4 ** p["Level"]
    check(all(q == k // per for k, q in enumerate(quality)), "face quality is not the base triangle")
    print(f"remesh layer: {len(rmesh.positions)} vertices, {len(rmesh.faces)} triangles = "
          f"{f_base} * 4^{p['Level']}, Euler characteristic {euler(rmesh)}, "
          f"{boundary_loops(rmesh.faces)} boundary loops, {components(rmesh.faces)} components, "
          f"{'orientable' if orientable(rmesh.faces) else 'non-orientable'}")


def check_bad(a, name, case, work, in_path):
    out = os.path.join(work, "out_input.ply")
    rc, log = run_meshlab(a, ["-i", in_path, "-o", out, "-m", "vc", "vq",
                                "-s", os.path.join(work, "script.mlx")],
                            os.path.join(work, "meshlabserver.log"))
    # meshlabserver ends a failed script with exit(-1): status 255, and so
    # does the runner. A crash would be a signal (xvfb-run passes 128 +
    # signal, or a negative status).
    check(rc == 255, f"expected {front(a)} to report the failure (exit status 255), "
                     f"got {rc}; log:\n{log}")
    filt = case.get("filter", FILTER)
    check(f"Problem with filter: {filt}" in log, f"no filter failure in the log:\n{log}")
    failure = [l for l in log.splitlines() if f"{filt} failed: " in l]
    check(failure, f"the filter's error message is not in the log:\n{log}")
    for text in case["expect"]:
        check(text.lower() in failure[0].lower(), f"the error message lacks {text!r}: {failure[0]}")
    check(not os.path.exists(out), "a mesh was saved although the filter failed")
    print("failed cleanly: " + failure[0].split("failed: ", 1)[1])


def check_face(a, name, case, work, in_path):
    """The face-based method of Eck et al.: the input's faces get the tile in
    colour and quality, equal to the command line's face tiles; the
    retriangulated layer is the input with the same tiles."""
    p = case["params"]
    cli_out = os.path.join(work, "cli")
    cmd = [a.cli, in_path, "-o", cli_out, "--seed", str(p["Seed"]), "--method", "face", "--quiet"]
    print("$ " + " ".join(cmd), flush=True)
    cli = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    check(cli.returncode == 0, f"vtile --method face failed ({cli.returncode}): {cli.stderr}")
    theirs = [float(t) for t in read_ply(os.path.join(cli_out, "tiles.ply"))["face"].data["tile"]]
    # The current layer (-o without -l) is the input; layer 1 the retriangulated one.
    for layer, what in [([], "input"), (["-l", "1"], "retriangulated layer")]:
        out = os.path.join(work, f"out_{len(layer)}.ply")
        rc, log = run_meshlab(a, ["-i", in_path, "-o", out] + layer + ["-m", "fc", "fq",
                                    "-s", os.path.join(work, "script.mlx")],
                                os.path.join(work, f"meshlabserver_{len(layer)}.log"))
        check(rc == 0, f"the filter failed with the face-based method ({rc}):\n{log}")
        # The log says which method ran.
        check("Vertex-based Voronoi Tiling, face-based method (Eck et al.): " in log
              and "Vertex-based Voronoi Tiling: " not in log,
              f"the log does not say that the face-based method ran:\n{log}")
        faces = read_ply(out)["face"].data
        check(faces["quality"] == theirs, f"face-based tiles of the {what} differ from the CLI's")
        check(all(colour_of_face(faces, i) != (128, 128, 128) for i in range(len(theirs))),
              f"a face of the {what} has no tile colour")
    print(f"face-based: {len(theirs)} faces, same tiles as the CLI in the input and the layer")


def colour_of_face(faces, i):
    return (faces["red"][i], faces["green"][i], faces["blue"][i])


def run_case(a, name):
    case = CASES[name]
    work = os.path.join(a.work, name)
    if os.path.exists(work):
        shutil.rmtree(work)
    os.makedirs(work)
    if isinstance(case["mesh"], tuple):
        path = os.path.join(a.shared, case["mesh"][1])
        if not os.path.isfile(path):
            print(f"skipped: {path} is absent")
            return SKIP
        in_path, expected = path, None
        if path.endswith(".obj"):
            # MeshLab 2020.09's OBJ importer aborts on these files (an
            # assertion in vcglib's import_obj.h): hand it a PLY copy.
            in_path = os.path.join(work, "in.ply")
            write_ply(in_path, read_obj(path))
    else:
        expected = case["mesh"]()
        in_path = os.path.join(work, "in.ply")
        write_ply(in_path, expected)
        if case.get("before"):
            expected = None  # MeshLab changes it before the filter runs
    with open(os.path.join(work, "script.mlx"), "w") as f:
        f.write(mlx(a, case))
    if case.get("face"):
        check_face(a, name, case, work, in_path)
    elif "expect" in case:
        check_bad(a, name, case, work, in_path)
    elif case.get("filter") == REMESH_FILTER:
        check_remesh(a, name, case, work, in_path, expected)
    else:
        check_good(a, name, case, work, in_path, expected)
    return 0


def front(a):
    return "meshlab_runner" if a.runner else "meshlabserver"


PARAMETERS = [("TargetTiles", "Int"), ("Seed", "Int"), ("CutRatio", "Float"),
              ("Method", "Enum"), ("ColorInput", "Bool"), ("AddRetriangulated", "Bool"),
              ("AddBaseMesh", "Bool")]
REMESH_PARAMETERS = [("TargetTiles", "Int"), ("Seed", "Int"), ("CutRatio", "Float"),
                     ("Level", "Int")]


def check_dump(a):
    """meshlabserver -d (or the runner's) lists the filter with its seven
    parameters."""
    if a.runner:
        return check_dump_runner(a)
    dump = os.path.join(a.work, "filters.txt")
    rc, log = run_meshlab(a, ["-d", dump], os.path.join(a.work, "dump.log"))
    check(rc == 0, f"meshlabserver -d failed ({rc}):\n{log}")
    with open(dump, errors="replace") as f:
        text = f.read()
    check(f" {FILTER} \n" in text, f"{FILTER} is not in meshlabserver's filter list")
    section = text.split(f" {FILTER} \n", 1)[1].split("\\section", 1)[0]
    types = [l.split("\\c ", 1)[1].split()[0] for l in section.splitlines() if "\\c " in l]
    check(types == [t for _, t in PARAMETERS], f"unexpected parameters: {types}")
    check("Multiresolution Analysis of Arbitrary Meshes" in section, "the help text cites no paper")
    print(f"{FILTER} listed with parameters {types}")
    check(f" {REMESH_FILTER} \n" in text, f"{REMESH_FILTER} is not in meshlabserver's filter list")
    section = text.split(f" {REMESH_FILTER} \n", 1)[1].split("\\section", 1)[0]
    types = [l.split("\\c ", 1)[1].split()[0] for l in section.splitlines() if "\\c " in l]
    check(types == [t for _, t in REMESH_PARAMETERS], f"unexpected remesh parameters: {types}")
    check("Multiresolution Analysis of Arbitrary Meshes" in section
          and "Vertex-based Delaunay Triangulation" in section,
          "the remesh filter's help text cites neither paper")
    print(f"{REMESH_FILTER} listed with parameters {types}")
    return 0


def check_dump_runner(a):
    """The runner's -d: JSON with each filter's parameters by name."""
    dump = os.path.join(a.work, "filters.json")
    rc, log = run_meshlab(a, ["-d", dump], os.path.join(a.work, "dump.log"))
    check(rc == 0, f"meshlab_runner -d failed ({rc}):\n{log}")
    with open(dump) as f:
        listing = json.load(f)
    check(listing["meshlab"] == a.meshlab_version,
          f"the runner is built for MeshLab {listing['meshlab']}, not {a.meshlab_version}")
    ours = [f for f in listing["filters"] if f["name"] == FILTER]
    check(len(ours) == 1, f"{FILTER} is listed {len(ours)} times; log:\n{log}")
    f = ours[0]
    got = [(p["name"], p["type"].replace("Rich", "")) for p in f["parameters"]]
    check(got == PARAMETERS, f"unexpected parameters: {got}")
    defaults = {p["name"]: p.get("default") for p in f["parameters"]}
    want = params()
    want["AddBaseMesh"] = False
    for name, value in want.items():
        check(defaults[name] == value or (isinstance(value, float)
                                          and abs(defaults[name] - value) < 1e-6),
              f"parameter {name}: default {defaults[name]!r}, expected {value!r}")
    # Filters > Remeshing, and Color Creation (per vertex, per face).
    check(f["class"] == 0x4 | 0x8 | 0x10, f"filter class {f['class']:#x}")
    check("Multiresolution Analysis of Arbitrary Meshes" in f["info"], "the help text cites no paper")
    # Both methods' outputs: vertex colour and quality (vertex-based), face
    # colour and quality (face-based), and new layers.
    want = ["vertex colour", "vertex quality", "face colour", "face quality",
            "vertex number", "face number"]
    check(f["post_condition"] == want,
          f"postCondition declares {f['post_condition']}, expected {want}")
    print(f"{FILTER} listed by MeshLab {listing['meshlab']} with parameters {got}")
    ours = [f for f in listing["filters"] if f["name"] == REMESH_FILTER]
    check(len(ours) == 1, f"{REMESH_FILTER} is listed {len(ours)} times; log:\n{log}")
    f = ours[0]
    got = [(p["name"], p["type"].replace("Rich", "")) for p in f["parameters"]]
    check(got == REMESH_PARAMETERS, f"unexpected remesh parameters: {got}")
    defaults = {p["name"]: p.get("default") for p in f["parameters"]}
    for name, value in remesh_params().items():
        check(defaults[name] == value or (isinstance(value, float)
                                          and abs(defaults[name] - value) < 1e-6),
              f"remesh parameter {name}: default {defaults[name]!r}, expected {value!r}")
    check(f["class"] == 0x4, f"remesh filter class {f['class']:#x} (Remeshing is 0x4)")
    check("Multiresolution Analysis of Arbitrary Meshes" in f["info"]
          and "Vertex-based Delaunay Triangulation" in f["info"],
          "the remesh filter's help text cites neither paper")
    check(f["post_condition"] == ["vertex number", "face number"],
          f"remesh postCondition declares {f['post_condition']}")
    print(f"{REMESH_FILTER} listed by MeshLab {listing['meshlab']} with parameters {got}")
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--work", required=True, help="scratch folder of the tests")
    ap.add_argument("--prefix", required=True, help="the private MeshLab prefix")
    ap.add_argument("--build-dir", help="the plugin's build folder (for cmake --install)")
    ap.add_argument("--cmake", default="cmake")
    ap.add_argument("--cli", help="the vtile command line")
    ap.add_argument("--shared", help="the ../shared/meshes folder")
    ap.add_argument("--meshlab-version", default="2020.09", help="the MeshLab the plugin is built for")
    ap.add_argument("--meshlabserver", help="meshlabserver (MeshLab 2020.09)")
    ap.add_argument("--runner", help="meshlab_runner (MeshLab 2022.02, instead of meshlabserver)")
    ap.add_argument("--meshlab", default="/usr/bin/meshlab")
    ap.add_argument("--meshlab-common", default="/usr/lib/x86_64-linux-gnu/meshlab/libmeshlab-common.so")
    ap.add_argument("--xvfb-run", default="xvfb-run")
    ap.add_argument("what", choices=["prefix", "dump", "case", "list"])
    ap.add_argument("name", nargs="?")
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    try:
        if a.what == "list":
            print("\n".join(CASES))
            return 0
        if a.what == "prefix":
            setup_prefix(a)
            return 0
        if a.what == "dump":
            return check_dump(a)
        if a.name not in CASES:
            ap.error(f"unknown case {a.name!r}; cases: {', '.join(CASES)}")
        return run_case(a, a.name)
    except Failure as e:
        print(f"FAILED: {e}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
