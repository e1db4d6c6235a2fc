#!/usr/bin/env python3
"""Reads h5dump text (of /metrics/* datasets and a few attributes of a mushy results.h5) on
stdin and prints the run's wall time, DEM step cost, grain-steps per second and the split of
the time. No h5py: the numbers come from h5dump's DATA blocks. Used by run_default.sh."""
import argparse
import math
import re
import sys

NUMBER = re.compile(r"[-+]?(?:nan|inf|\d+\.?\d*(?:[eE][-+]?\d+)?|\.\d+(?:[eE][-+]?\d+)?)",
                    re.IGNORECASE)


def blocks(text, kind):
    """{name: the text of the first DATA { ... } after each `kind "name" {` header}."""
    out = {}
    for m in re.finditer(kind + r' "([^"]+)" \{.*?DATA \{(.*?)\n\s*\}', text, re.DOTALL):
        out[m.group(1)] = m.group(2)
    return out


def numbers(data):
    data = re.sub(r"\(\s*\d+(?:\s*,\s*\d+)*\s*\):", " ", data)  # drop the "(i):" indices
    return [float(v) for v in NUMBER.findall(data)]


def string(data):
    m = re.search(r'"(.*)"', data, re.DOTALL)
    return m.group(1) if m else "?"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--wall", type=float, default=math.nan,
                    help="wall clock of the whole mushy run process, s (nan = unknown)")
    ap.add_argument("--file", default="results.h5")
    a = ap.parse_args()
    text = sys.stdin.read()
    ds = {k.rsplit("/", 1)[-1]: numbers(v) for k, v in blocks(text, "DATASET").items()}
    at = blocks(text, "ATTRIBUTE")
    if "dem_steps" not in ds:
        sys.exit("h5dump_report.py: no /metrics/dem_steps in the input")

    def total(name):  # the stroke's rows (row 0 is the packed state), NaN skipped
        return sum(v for v in ds.get(name, [])[1:] if not math.isnan(v))

    grains = numbers(at.get("grain_count", "nan"))[0]
    packing = numbers(at.get("wall_time", "nan"))[0]
    increments = len(ds["dem_steps"]) - 1
    steps = total("dem_steps")
    wall_total, wall_fem, wall_dem = total("wall_total"), total("wall_fem"), total("wall_dem")
    transport = total("wall_transport")
    parts = {k: total("dem_time_" + k) for k in ("neighbour", "contact", "liquid", "integrate")}
    dem_engine = total("dem_time_total")
    orchestration = wall_total - wall_fem - wall_dem
    run = a.wall
    run_label = "whole run (wall clock of mushy run)"
    if math.isnan(run):  # --report on an existing run: the process's wall clock is unknown
        run = wall_total + packing
        run_label = "whole run (estimated: stroke + packing)"

    print()
    print(f"run {a.file}: status {string(at.get('status', ''))}, mode {string(at.get('mode', ''))}, "
          f"{grains:.0f} grains, {increments} increments")
    print(f"  {run_label:37s}{run:10.2f} s")
    print(f"  stroke (sum of /metrics/wall_total)  {wall_total:10.2f} s")
    print(f"  packing (/setup/packing@wall_time)   {packing:10.2f} s")
    print(f"  DEM steps in the stroke              {steps:10.0f}")
    if steps > 0:
        print(f"  time per DEM step                    {1e3 * wall_dem / steps:10.4f} ms "
              f"(DEM wall seen by the orchestrator); {1e3 * dem_engine / steps:.4f} ms in the engine")
        print(f"  grain x steps per second             {grains * steps / wall_dem:10.4g} "
              f"(orchestrator's DEM wall); {grains * steps / dem_engine:.4g} in the engine")
        ev = total("contact_evaluations")
        print(f"  pair evaluations per grain-step      {ev / (grains * steps):10.3f} "
              f"(fallbacks to Perram-Wertheim: {total('contact_failures'):.0f})")
    rows = [
        ("contact detection + laws", parts["contact"]),
        ("neighbour search", parts["neighbour"]),
        ("liquid drag", parts["liquid"]),
        ("integration", parts["integrate"]),
        ("DEM, rest of advance()", dem_engine - sum(parts.values())),
        ("FEM", wall_fem),
        ("transport (wall_transport)", transport),
        ("orchestration (increment - FEM - DEM)", orchestration),
        ("transport + orchestration", transport + orchestration),
        ("outside increments (start, packing, writing, plots)", run - wall_total),
    ]
    print()
    print(f"  {'where':52s} {'s':>10s} {'% of run':>9s} {'% stroke':>9s}")
    for label, t in rows:
        pr = 100 * t / run if run > 0 else math.nan
        ps = 100 * t / wall_total if wall_total > 0 and not label.startswith("outside") else math.nan
        print(f"  {label:52s} {t:10.3f} {pr:9.2f} {ps:9.2f}")
    pct = (lambda t: 100 * t / run) if run > 0 else (lambda t: math.nan)
    everything_else = run - wall_fem - dem_engine - packing
    print(f"\n  transport + orchestration share of the run: {pct(transport + orchestration):.2f} % "
          f"within the increments (transport alone {pct(transport):.3f} %); "
          f"{pct(everything_else):.2f} % counting start-up, results writing and plots "
          f"(the run minus FEM, DEM engine and packing)")

if __name__ == "__main__":
    main()
