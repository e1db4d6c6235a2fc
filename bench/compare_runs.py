#!/usr/bin/env python3
"""Compares two finished runs of one scene (e.g. the default case with the deal.II capsule and
the same grains in the kinematic capsule) on what a user reads: A and the cropped A against
reduction, the crop loss C, the magnet pressure and die load, and the grid of A and of the
solid fraction at every frame both runs stored.

  bench/compare_runs.py RUN_A/results.h5 RUN_B/results.h5 [--at 25,50]

--at: the reductions (in %) at which to print the rows (default 10,25,40,50; a row is printed
at the increment nearest to each). Uses h5dump (no h5py); builds and runs nothing.
"""
import argparse
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from h5dump_report import blocks, numbers  # noqa: E402

SERIES = ["reduction", "alignment", "alignment_cropped", "crop_loss", "magnet_pressure",
          "die_load", "solid_fraction", "inertial_number"]


def read(h5, names):
    env = dict(os.environ, HDF5_USE_FILE_LOCKING="FALSE")
    p = subprocess.run(["h5dump"] + sum((["-d", n] for n in names), []) + [h5],
                       capture_output=True, text=True, env=env)
    if p.returncode != 0:
        sys.exit("compare_runs.py: h5dump %s: %s" % (h5, p.stderr.strip()))
    return {k: numbers(v) for k, v in blocks(p.stdout, "DATASET").items()}


def grid_rows(h5):
    d = read(h5, ["/distribution/alignment", "/distribution/solid_fraction"])
    return d.get("/distribution/alignment", []), d.get("/distribution/solid_fraction", [])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--at", default="10,25,40,50")
    ap.add_argument("--grid", type=int, default=16, help="cells per grid (nx * ny)")
    args = ap.parse_args()
    runs = [read(h, ["/metrics/" + s for s in SERIES]) for h in (args.a, args.b)]
    print("A = %s\nB = %s\n" % (args.a, args.b))
    print("%-8s %-18s %10s %10s %10s" % ("r (%)", "metric", "A", "B", "B - A"))
    for target in (float(v) for v in args.at.split(",")):
        if not all(run["/metrics/reduction"] for run in runs):
            sys.exit("compare_runs.py: a run has no /metrics/reduction")
        idx = [min(range(len(run["/metrics/reduction"])),
                   key=lambda i: abs(run["/metrics/reduction"][i] * 100 - target)) for run in runs]
        for s in SERIES[1:]:
            va, vb = (runs[k]["/metrics/" + s][idx[k]] for k in range(2))
            print("%-8.1f %-18s %10.4g %10.4g %10.3g" % (target, s, va, vb, vb - va))
        print()
    ga, sa = grid_rows(args.a)
    gb, sb = grid_rows(args.b)
    n = args.grid
    red = runs[0]["/metrics/reduction"]  # /distribution row j is /metrics row j + 1
    rows = min(len(ga), len(gb)) // n
    print("grid (each run's own %d cells over its magnet's bounding box):" % n)
    for target in (float(v) for v in args.at.split(",")):
        j = min(range(rows), key=lambda i: abs(red[i + 1] * 100 - target))
        da = [gb[j * n + i] - ga[j * n + i] for i in range(n)]
        ds = [sb[j * n + i] - sa[j * n + i] for i in range(n)]
        print("  r %4.1f %%: A per cell max |B - A| %.4f (cell means %.4f, %.4f); solid "
              "fraction per cell max |B - A| %.4f" % (red[j + 1] * 100, max(abs(v) for v in da),
                                                     sum(ga[j * n:(j + 1) * n]) / n,
                                                     sum(gb[j * n:(j + 1) * n]) / n,
                                                     max(abs(v) for v in ds)))

if __name__ == "__main__":
    main()
