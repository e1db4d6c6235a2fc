#!/usr/bin/env python3
"""Whole-run coupling benchmarks, measured side by side on this machine (see bench/README.md):

  1. pipelined against sequential one-way (the FEM a step ahead of the DEM on two cores);
  2. two-way implicit against explicit and one-way: iterations per increment, wall time, and
     how far the results are apart, so a user can see what the accuracy costs.

  bench/coupling_runs.py [--repeat N] [--only pipeline|twoway|dealii]

Uses build/bin/mushy (or $MUSHY_BIN) and h5dump; builds nothing. Runs go to /tmp/mushy_bench_*.
"""
import argparse
import os
import re
import statistics
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from h5dump_report import blocks, numbers  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MUSHY = os.environ.get("MUSHY_BIN", os.path.join(ROOT, "build", "bin", "mushy"))


def run(case, name, sets, allow_failure=False):
    out = "/tmp/mushy_bench_coupling"
    args = [MUSHY, "run", os.path.join(ROOT, case), "--set", "run.output_dir=" + out,
            "--set", "run.name=" + name, "--set", "output.plots=false",
            "--set", "output.progress=false"]
    for s in sets:
        args += ["--set", s]
    t0 = time.monotonic()
    p = subprocess.run(args, capture_output=True, text=True)
    wall = time.monotonic() - t0
    if p.returncode != 0:
        if not allow_failure:
            sys.exit("run %s failed:\n%s%s" % (name, p.stdout, p.stderr))
        return wall, None, (p.stdout + p.stderr).strip().splitlines()[0]
    return wall, os.path.join(out, name, "results.h5"), ""


def run_ok(case, name, sets):
    w, h5, _ = run(case, name, sets)
    return w, h5


def series(h5, names):
    text = subprocess.run(["h5dump"] + sum((["-d", n] for n in names), []) + [h5],
                          capture_output=True, text=True, check=True).stdout
    data = blocks(text, "DATASET")
    return {n: numbers(data[n]) for n in names}


def pipeline(repeat):
    case = "cases/plane_strain_capsule.toml"
    # FEM and DEM of similar cost per increment, so that overlapping them can show.
    sets = ["grains.count=40", "stroke.final_reduction=10%", "stroke.increments=10",
            "output.frames_at=[0%]"]
    walls = {"false": [], "true": []}
    for i in range(repeat):
        for p in ("false", "true") if i % 2 == 0 else ("true", "false"):
            w, h5 = run_ok(case, "pipeline_" + p, sets + ["run.pipeline=" + p])
            walls[p].append(w)
            s = series(h5, ["/metrics/alignment", "/metrics/wall_fem", "/metrics/wall_dem"])
            walls.setdefault("a_" + p, s["/metrics/alignment"])
            walls.setdefault("fem_" + p, sum(x for x in s["/metrics/wall_fem"][1:]))
            walls.setdefault("dem_" + p, sum(x for x in s["/metrics/wall_dem"][1:]))
    seq, pip = statistics.median(walls["false"]), statistics.median(walls["true"])
    same = walls["a_false"] == walls["a_true"]
    print("pipelined one-way (deal.II, 0.5 mm elements, 40 grains, 10 increments, %d runs each)"
          % repeat)
    print("  sequential %.2f s, pipelined %.2f s: speed-up %.2f (FEM %.2f s, DEM %.2f s of the "
          "stroke; the bound is (FEM + DEM) / max(FEM, DEM) = %.2f)" %
          (seq, pip, seq / pip, walls["fem_false"], walls["dem_false"],
           (walls["fem_false"] + walls["dem_false"]) /
           max(walls["fem_false"], walls["dem_false"])))
    print("  alignment identical: %s" % same)


def twoway(case, label, base, modes):
    names = ["/metrics/magnet_pressure", "/metrics/magnet_volume", "/metrics/alignment",
             "/metrics/coupling_iterations", "/interface/coords"]
    res = {}
    failed = {}
    for mode, extra in modes:
        w, h5, why = run(case, "twoway_" + mode.replace("/", "_"), base + extra, True)
        if h5:
            res[mode] = (w, series(h5, names))
        else:
            failed[mode] = why
    ref = res[modes[-1][0]][1]
    print(label)
    print("  %-26s %8s %10s %12s %12s %12s %10s" % ("mode", "wall s", "iterates", "p end MPa",
                                                  "V/V0 - 1", "max |dx| um", "A end"))
    for mode, _ in modes:
        if mode in failed:
            print("  %-26s failed: %s" % (mode, failed[mode][:150]))
            continue
        w, s = res[mode]
        its = [x for x in s["/metrics/coupling_iterations"][1:] if x == x]
        dx = max(abs(a - b) for a, b in zip(s["/interface/coords"], ref["/interface/coords"]))
        v = s["/metrics/magnet_volume"]
        print("  %-26s %8.2f %10s %12.3f %12.3g %12.4g %10.4f" %
              (mode, w, "%.2f/inc" % (sum(its) / len(its)) if its else "-",
               1e-6 * s["/metrics/magnet_pressure"][-1], v[-1] / v[0] - 1, 1e6 * dx,
               s["/metrics/alignment"][-1]))
    print("  (max |dx|: largest interface-node difference from the last row)")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--only", choices=["pipeline", "twoway", "dealii"])
    a = ap.parse_args()
    if a.only in (None, "pipeline"):
        pipeline(a.repeat)
    if a.only in (None, "twoway"):
        base = ["grains.count=100", "stroke.final_reduction=10%", "stroke.increments=10",
                "output.frames_at=[0%]", "liquid.cavity_bulk_modulus=2000MPa"]
        twoway("cases/plane_strain_capsule_kinematic.toml",
               "kinematic capsule, 100 grains, 10 increments to 10 %, K = 2000 MPa",
               base, [("one-way", ["run.mode=one-way"]),
                      ("two-way-explicit", ["run.mode=two-way-explicit"]),
                      ("two-way-implicit/iqn-ils", ["run.mode=two-way-implicit",
                                                    "coupling.acceleration=iqn-ils"]),
                      ("two-way-implicit/aitken", ["run.mode=two-way-implicit"])])
    if a.only in (None, "dealii"):
        base = ["grains.count=60", "stroke.final_reduction=5%", "stroke.increments=5",
                "fem.element_size=1mm", "output.frames_at=[0%]",
                "liquid.cavity_bulk_modulus=2000MPa"]
        twoway("cases/plane_strain_capsule.toml",
               "deal.II capsule, 60 grains, 5 increments to 5 %, K = 2000 MPa", base,
               [("one-way", ["run.mode=one-way"]),
                ("two-way-explicit", ["run.mode=two-way-explicit"]),
                ("two-way-implicit/iqn-ils", ["run.mode=two-way-implicit",
                                              "coupling.acceleration=iqn-ils"]),
                ("two-way-implicit/aitken", ["run.mode=two-way-implicit"])])
        base[-1] = "liquid.cavity_bulk_modulus=40000MPa"
        twoway("cases/plane_strain_capsule.toml",
               "deal.II capsule, the same with K = 40 GPa (the shipped two-way case's)", base,
               [("one-way", ["run.mode=one-way"]),
                ("two-way-implicit/aitken", ["run.mode=two-way-implicit"])])


if __name__ == "__main__":
    main()
