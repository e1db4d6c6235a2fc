#!/usr/bin/env python3
"""The default case on 1 and 2 DEM threads (run.threads), side by side on this machine (issue 15):

  bench/dem_threads.py [--repeat N] [--reduction 10%] [--case cases/plane_strain_capsule.toml]
                       [--set KEY=VALUE ...]

Each repetition runs the case shortened to --reduction once with run.threads = 1 and once with
2, in alternating order, each into a fresh folder. Reported per thread count, as medians: the
run's wall time, the DEM's wall time over the increments (summary.txt) and its split into
contact / liquid drag / neighbour / integration (results.h5 /metrics/dem_time_*, via h5dump),
and the ratios 1 thread / 2 threads. Every 2-thread run's /frames and /metrics other than the
wall-clock timings are checked equal to the 1-thread run's with h5diff (same seed, same result).
Uses build/bin/mushy (or $MUSHY_BIN); builds nothing. Folders in /tmp/mushy_bench_threads.
"""
import argparse
import os
import re
import shutil
import statistics
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MUSHY = os.environ.get("MUSHY_BIN", os.path.join(ROOT, "build", "bin", "mushy"))
OUT = "/tmp/mushy_bench_threads"
PHASES = ["contact", "liquid", "neighbour", "integrate"]
NUMBER = re.compile(r"[-+]?(?:nan|\d+\.?\d*(?:[eE][-+]?\d+)?)", re.IGNORECASE)


def h5_sum(h5, dataset):
    text = subprocess.run(["h5dump", "-d", dataset, h5], capture_output=True, text=True).stdout
    m = re.search(r"DATA \{(.*?)\n\s*\}", text, re.DOTALL)
    if not m:
        return float("nan")
    data = re.sub(r"\(\s*\d+(?:\s*,\s*\d+)*\s*\):", " ", m.group(1))
    return sum(v for v in map(float, NUMBER.findall(data)) if v == v)


def run(case, reduction, threads, folder, sets=()):
    shutil.rmtree(folder, ignore_errors=True)
    t0 = time.monotonic()
    p = subprocess.run([MUSHY, "run", case, "--set", "stroke.final_reduction=" + reduction,
                        "--set", "run.threads=%d" % threads, "--set", "run.output_dir=" + folder,
                        "--set", "run.name=run"] + [a for kv in sets for a in ("--set", kv)],
                       capture_output=True, text=True)
    wall = time.monotonic() - t0
    if p.returncode != 0:
        sys.exit("run.threads=%d failed:\n%s" % (threads, p.stdout[-2000:] + p.stderr[-2000:]))
    h5 = os.path.join(folder, "run", "results.h5")
    r = {"wall": wall, "dem": h5_sum(h5, "/metrics/wall_dem"), "h5": h5}
    for ph in PHASES:
        r[ph] = h5_sum(h5, "/metrics/dem_time_" + ph)
    return r


def same_results(a, b):
    """h5diff of the frames and of every metric that is not a wall-clock timing."""
    listing = subprocess.run(["h5ls", a + "/metrics"], capture_output=True, text=True).stdout
    names = [l.split()[0] for l in listing.splitlines() if l.strip()]
    timing = lambda n: n.startswith("wall_") or (n.startswith("dem_time_") and n != "dem_time")
    objects = ["/frames"] + ["/metrics/" + n for n in names if not timing(n)]
    for o in objects:
        if subprocess.run(["h5diff", a, b, o, o], capture_output=True).returncode != 0:
            return o
    return None


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--reduction", default="10%")
    ap.add_argument("--case", default=os.path.join(ROOT, "cases/plane_strain_capsule.toml"))
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="a case override for every run (e.g. output.frames_at=[])")
    a = ap.parse_args()
    os.makedirs(OUT, exist_ok=True)
    results = {1: [], 2: []}
    for rep in range(a.repeat):
        for t in ((1, 2) if rep % 2 == 0 else (2, 1)):
            r = run(a.case, a.reduction, t, os.path.join(OUT, "r%d_t%d" % (rep, t)), a.set)
            results[t].append(r)
            print("rep %d threads %d: wall %.1f s, DEM %.1f s" % (rep, t, r["wall"], r["dem"]),
                  flush=True)
        diff = same_results(results[1][-1]["h5"], results[2][-1]["h5"])
        if diff:
            sys.exit("rep %d: 1 and 2 threads differ in %s" % (rep, diff))
    med = {t: {k: statistics.median(r[k] for r in results[t]) for k in ["wall", "dem"] + PHASES}
           for t in results}
    print("\nmedians of %d repetitions, %s to %s (s)" % (a.repeat, os.path.basename(a.case),
                                                       a.reduction))
    print("%-12s %10s %10s %8s" % ("", "1 thread", "2 threads", "1/2"))
    for k in ["wall", "dem"] + PHASES:
        label = {"wall": "run", "dem": "DEM"}.get(k, "  " + k)
        print("%-12s %10.2f %10.2f %8.2f" % (label, med[1][k], med[2][k],
                                             med[1][k] / med[2][k] if med[2][k] > 0 else float("nan")))
    print("results: 1 and 2 threads bit-identical (/frames and the non-timing /metrics, h5diff)")
    print("DEM speed-up on 2 threads: %.2f (run: %.2f)" % (med[1]["dem"] / med[2]["dem"],
                                                          med[1]["wall"] / med[2]["wall"]))


if __name__ == "__main__":
    main()
