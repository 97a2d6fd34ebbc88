#!/usr/bin/env python3
"""MeshLab's Iso-parametrization + Iso-parametrization Remeshing through
PyMeshLab, for the comparison in docs/remesh.md (a script dependency only:
`python3 -m venv V && V/bin/pip install pymeshlab`).

    V/bin/python scripts/iso_compare_pymeshlab.py OUT_DIR MESH... \
        [--rates 10,18] [--runs 3] [--timeout 300]

Each mesh runs in a child process (Iso-parametrization may hang or crash),
once per run and sampling rate, with its default parameters otherwise. Prints
one line per try: `<mesh> rate <r> run <k> ok|failed|timeout|crashed <s> <faces>
[message]`, and keeps the first successful remesh of each rate as
`OUT_DIR/<mesh>.iso<r>.ply`. The distances are then measured with vtile's own
measure, beside vtile's remesh at the nearest triangle count:

    VT_ISO_DIR=OUT_DIR cargo test --release -p vtile-cli \
        --test remesh_shared_meshes iso -- --ignored --nocapture
"""
import argparse
import multiprocessing as mp
import os
import sys
import time


def iso_remesh(path, rate, out, queue):
    # MeshLab's filters print progress on the C stdout: keep it off the table.
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)
    os.dup2(devnull, 2)
    import pymeshlab

    try:
        ms = pymeshlab.MeshSet()
        ms.load_new_mesh(path)
        ms.compute_iso_parametrization()
        ms.generate_iso_parametrization_remeshing(samplingrate=rate)
        ms.save_current_mesh(out, save_vertex_color=False, save_face_color=False)
        queue.put(("ok", ms.current_mesh().face_number(), ""))
    except Exception as e:  # PyMeshLab reports a refusal as an exception
        # The first line names the filter, the rest says why.
        lines = str(e).splitlines() or [type(e).__name__]
        queue.put(("failed", 0, lines[-1].removeprefix("Details: ")))


def one_try(path, rate, out, limit):
    queue = mp.Queue()
    child = mp.Process(target=iso_remesh, args=(path, rate, out, queue))
    start = time.monotonic()
    child.start()
    child.join(limit)
    secs = time.monotonic() - start
    if child.is_alive():
        child.kill()
        child.join()
        return "timeout", secs, 0, ""
    if queue.empty():
        return "crashed", secs, 0, f"exit code {child.exitcode}"
    status, faces, message = queue.get()
    return status, secs, faces, message


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out_dir")
    parser.add_argument("meshes", nargs="+")
    parser.add_argument("--rates", default="10,18")
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--timeout", type=float, default=300)
    args = parser.parse_args()
    os.makedirs(args.out_dir, exist_ok=True)
    for path in args.meshes:
        name = os.path.basename(path)
        for rate in [int(r) for r in args.rates.split(",")]:
            kept = os.path.join(args.out_dir, f"{name}.iso{rate}.ply")
            for run in range(1, args.runs + 1):
                scratch = os.path.join(args.out_dir, f".{name}.{rate}.{run}.ply")
                status, secs, faces, message = one_try(path, rate, scratch, args.timeout)
                if status == "ok" and not os.path.exists(kept):
                    os.replace(scratch, kept)
                elif os.path.exists(scratch):
                    os.remove(scratch)
                print(f"{name} rate {rate} run {run} {status} {secs:.1f} {faces} {message}".rstrip(),
                      flush=True)


if __name__ == "__main__":
    sys.exit(main())
