#!/usr/bin/env python3
"""Throughput of `mushy sweep` against the pool's workers (1, 2) and the MPI ranks (1, 2), side by
side on this machine (issue 16, docs/cluster.md):

  bench/sweep_throughput.py [--repeat N] [--seeds N] [--mpirun-args "..."]

The same small grid (small_capsule, 2 x 2 conditions x --seeds seeds, 4 increments each) is run
four ways, each into a fresh folder so nothing is reused:

  pool w1   mushy sweep --jobs 1              pool w2   mushy sweep --jobs 2
  mpi  r1   mpirun -n 1 mushy sweep --jobs 1  mpi  r2   mpirun -n 2 mushy sweep --jobs 1

The four are interleaved (rotated each repetition) and the medians of the wall times compared:
throughput is runs / wall time of the whole command (set-up, runs, sweep.h5 and plots). Uses
build/bin/mushy (or $MUSHY_BIN) and mpirun; builds nothing. Folders in /tmp/mushy_bench_sweep.
"""
import argparse
import os
import shutil
import statistics
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MUSHY = os.environ.get("MUSHY_BIN", os.path.join(ROOT, "build", "bin", "mushy"))
OUT = "/tmp/mushy_bench_sweep"
# As root Open MPI wants these two (the tests set them too).
MPI_ENV = {"OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1",
           "OMPI_MCA_btl_vader_single_copy_mechanism": "none"}


def sweep_file(seeds):
    path = os.path.join(OUT, "sweep.toml")
    with open(path, "w") as f:
        f.write('case = "%s"\nseeds = %d\nstrategy = "grid"\n[set]\n"stroke.increments" = 4\n'
                '[[factors]]\nkey = "grains.aspect_ratio"\nlevels = [1.5, 2.5]\n'
                '[[factors]]\nkey = "grains.solid_fraction"\nlevels = ["65 %%", "70 %%"]\n'
                % (os.path.join(ROOT, "cases/tests/small_capsule.toml"), seeds))
    return path


def measure(way, file, rep, mpirun_args):
    out = os.path.join(OUT, "%s_%d" % (way.replace(" ", "_"), rep))
    shutil.rmtree(out, ignore_errors=True)
    kind, n = way.split()
    count = int(n[1:])
    args = [MUSHY, "sweep", file, "--out", out]
    env = dict(os.environ)
    if kind == "pool":
        args += ["--jobs", str(count)]
    else:
        args = ["mpirun", "-n", str(count)] + mpirun_args + args + ["--jobs", "1"]
        env.update(MPI_ENV)
    t0 = time.monotonic()
    p = subprocess.run(args, capture_output=True, text=True, env=env)
    wall = time.monotonic() - t0
    if p.returncode != 0:
        sys.exit("%s failed:\n%s%s" % (" ".join(args), p.stdout, p.stderr))
    return wall


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--seeds", type=int, default=2)
    ap.add_argument("--mpirun-args", default="--oversubscribe",
                    help='extra mpirun options, e.g. "--oversubscribe --bind-to none"')
    a = ap.parse_args()
    os.makedirs(OUT, exist_ok=True)
    file = sweep_file(a.seeds)
    runs = 4 * a.seeds
    ways = ["pool w1", "pool w2", "mpi r1", "mpi r2"]
    walls = {w: [] for w in ways}
    for rep in range(a.repeat):
        order = ways[rep % len(ways):] + ways[:rep % len(ways)]
        for w in order:
            walls[w].append(measure(w, file, rep, a.mpirun_args.split()))
            print("rep %d  %-8s %6.2f s" % (rep + 1, w, walls[w][-1]), flush=True)
    med = {w: statistics.median(walls[w]) for w in ways}
    print("\n%d runs per sweep, %d repetitions, medians (nproc %d, mpirun %s):"
          % (runs, a.repeat, os.cpu_count(), a.mpirun_args))
    for w in ways:
        print("  %-8s wall %6.2f s  throughput %5.2f runs/s  (min %.2f, max %.2f s)"
              % (w, med[w], runs / med[w], min(walls[w]), max(walls[w])))
    print("ratios of throughput:")
    print("  pool w2 / pool w1  %.2f" % (med["pool w1"] / med["pool w2"]))
    print("  mpi  r2 / mpi  r1  %.2f" % (med["mpi r1"] / med["mpi r2"]))
    print("  mpi  r1 / pool w1  %.2f  (what the launcher costs)" % (med["pool w1"] / med["mpi r1"]))
    print("  mpi  r2 / pool w2  %.2f" % (med["pool w2"] / med["mpi r2"]))


if __name__ == "__main__":
    main()
