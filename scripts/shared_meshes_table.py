#!/usr/bin/env python3
"""Tiles every valid mesh of ../shared/meshes with the `vtile` command line,
with condition (5) off and on, and prints a Markdown table of the results.

    cargo build --release && scripts/shared_meshes_table.py [--seed S]
"""
import json, os, subprocess, sys, tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MESHES = os.path.join(ROOT, "..", "shared", "meshes")
VALID = ["hoppe_mechpart_coarse.ply", "gc_cat_head.obj", "gc_moebius_tri.off",
         "libigl_3holes.off", "hoppe_mechpart.ply", "libigl_fertility.off",
         "ajc_rocker_arm.obj", "libigl_beetle.off", "stanford_bun_zipper.ply",
         "hoppe_bunny_holefilled.ply", "cyberware_horse.ply"]

def main():
    seed = sys.argv[sys.argv.index("--seed") + 1] if "--seed" in sys.argv else "0"
    if not os.path.isdir(MESHES):
        sys.exit(f"{MESHES} not found")
    exe = os.path.join(ROOT, "target", "release", "vtile")
    print("| mesh | cut ratio | triangles | tiles | restarts | (5) left | min tri/tile | max | mean | ms | verified |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for name in VALID:
            for ratio in ["0", "0.1"]:
                out = os.path.join(tmp, f"{name}-{ratio}")
                subprocess.run([exe, os.path.join(MESHES, name), "-o", out, "--cut-ratio", ratio,
                                "--seed", seed, "--quiet"], check=True)
                d = json.load(open(os.path.join(out, "report.json")))
                m, t = d["milliseconds"], d["triangles_per_tile"]
                ms = m["connectivity"] + m["tiling"] + m["base_mesh"] + m["retriangulate"]
                print(f"| {name} | {ratio} | {d['input']['triangles']} | {d['tiles']} | {d['restarts']} | "
                      f"{d['condition_5_violations']} | {t['min']} | {t['max']} | {t['mean']:.1f} | {ms:.1f} | "
                      f"{d['verification']['ok']} |")

main()
