#!/usr/bin/env python3
"""Renders the pictures of docs/remesh.md from the command line's outputs.

    python3 scripts/render_pictures.py [MESH] [--level J] [--seed S] [--out DIR]

Runs `target/release/vtile MESH --remesh-level J --ascii` into a temporary
folder, then draws three views with matplotlib (a script dependency only:
`pip install matplotlib numpy`), from the same camera:

- <name>-tiles.png: the retriangulated mesh, each triangle in its tile's
  colour (the colours the CLI wrote), tile borders drawn as mesh edges do;
- <name>-base.png: the Delaunay base mesh, flat shaded, in wireframe;
- <name>-remesh.png: the level-J remesh in wireframe.

Nothing here is part of the product; it only reads the PLY files the CLI
wrote. The default mesh is ../shared/meshes/libigl_fertility.off.
"""
import argparse
import os
import subprocess
import sys
import tempfile

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def read_ascii_ply(path):
    """Vertices (with their named properties) and faces (with theirs) of an
    ASCII PLY as the CLI writes it: one element per line."""
    with open(path) as f:
        lines = f.read().split("\n")
    elements, i = [], 1
    while lines[i] != "end_header":
        words = lines[i].split()
        if words[0] == "element":
            elements.append((words[1], int(words[2]), []))
        elif words[0] == "property":
            elements[-1][2].append(words[-1])
        i += 1
    i += 1
    out = {}
    for name, count, props in elements:
        rows = [lines[i + k].split() for k in range(count)]
        i += count
        if name == "vertex":
            out["vertex"] = {p: np.array([float(r[j]) for r in rows]) for j, p in enumerate(props)}
        else:
            faces = np.array([[int(x) for x in r[1:4]] for r in rows], dtype=np.int64)
            extra = {p: np.array([float(r[3 + j]) for r in rows]) for j, p in enumerate(props) if j > 0}
            out["face"] = (faces, extra)
    return out


def positions(ply):
    v = ply["vertex"]
    return np.stack([v["x"], v["y"], v["z"]], axis=1)


class Camera:
    """One view for all three pictures: the mesh's principal axes, the
    largest horizontal and the second vertical, seen along the smallest,
    slightly from above; the frame fits the mesh."""

    def __init__(self, p, elev=12.0):
        self.centre = p.mean(0)
        _, _, vt = np.linalg.svd(p - self.centre, full_matrices=False)
        # Screen x, depth, screen up: matplotlib's z is up.
        self.frame = np.stack([vt[0], vt[2], vt[1]])
        q = self.to_view(p)
        self.lo, self.hi = q.min(0), q.max(0)
        self.elev, self.azim = elev, -90.0
        e = np.radians(elev)
        self.view = np.array([0.0, -np.cos(e), np.sin(e)])

    def to_view(self, p):
        return (p - self.centre) @ self.frame.T

    def draw(self, path, p, faces, colors, edges, title):
        fig = plt.figure(figsize=(7, 4.6), dpi=110)
        ax = fig.add_subplot(projection="3d")
        tri = self.to_view(p)[faces]
        n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
        n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)
        # Two-sided Lambert shading: orientation is not assumed.
        shade = 0.35 + 0.65 * np.abs(n @ self.view)
        rgb = np.clip(colors * shade[:, None], 0, 1)
        # Painter's order, far to near (matplotlib has no depth buffer).
        order = np.argsort(tri.mean(1) @ self.view)
        coll = Poly3DCollection(tri[order], facecolors=rgb[order],
                                edgecolors=edges if edges else rgb[order],
                                linewidths=0.25 if edges else 0.05)
        ax.add_collection3d(coll)
        lo, hi = self.lo, self.hi
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        ax.set_zlim(lo[2], hi[2])
        ax.set_box_aspect(tuple(hi - lo), zoom=1.0)
        ax.view_init(elev=self.elev, azim=self.azim)
        ax.set_axis_off()
        ax.set_title(title, fontsize=10)
        fig.tight_layout()
        fig.savefig(path)
        plt.close(fig)
        print(f"wrote {path}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("mesh", nargs="?",
                    default=os.path.join(ROOT, "..", "shared", "meshes", "libigl_fertility.off"))
    ap.add_argument("--level", type=int, default=3)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", default=os.path.join(ROOT, "docs"))
    ap.add_argument("--vtile", default=os.path.join(ROOT, "target", "release", "vtile"))
    a = ap.parse_args()
    if not os.path.exists(a.mesh):
        sys.exit(f"render_pictures: no mesh at {a.mesh}")
    name = os.path.splitext(os.path.basename(a.mesh))[0].split("_")[-1]
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([a.vtile, a.mesh, "-o", tmp, "--ascii", "--quiet", "--seed", str(a.seed),
                        "--remesh-level", str(a.level)], check=True)
        retri = read_ascii_ply(os.path.join(tmp, "retriangulated.ply"))
        base = read_ascii_ply(os.path.join(tmp, "base.ply"))
        remesh = read_ascii_ply(os.path.join(tmp, "remesh.ply"))
    p = positions(retri)
    cam = Camera(p)
    faces, extra = retri["face"]
    colors = np.stack([extra["red"], extra["green"], extra["blue"]], axis=1) / 255.0
    tiles = len(base["vertex"]["x"])
    cam.draw(os.path.join(a.out, f"remesh-{name}-tiles.png"), p, faces, colors, None,
             f"{tiles} tiles ({len(faces)} triangles, retriangulated)")
    bf = base["face"][0]
    grey = np.full((len(bf), 3), 0.8)
    cam.draw(os.path.join(a.out, f"remesh-{name}-base.png"), positions(base), bf, grey, "k",
             f"base mesh: {tiles} vertices, {len(bf)} triangles")
    rf = remesh["face"][0]
    grey = np.full((len(rf), 3), 0.85)
    cam.draw(os.path.join(a.out, f"remesh-{name}-remesh.png"), positions(remesh), rf, grey, "k",
             f"level-{a.level} remesh: {len(rf)} triangles")


if __name__ == "__main__":
    main()
