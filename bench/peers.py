#!/usr/bin/env python3
"""mushy against its peers (LAMMPS, LIGGGHTS) on the scene "spheres-static", one core each.

The scene is ../shared/bench/peers/'s with flat frictional walls on all six sides instead of
periodic x and y (mushy's 3D engine has none): bench/peers/lammps_spheres_walls.in,
bench/peers/liggghts_spheres_walls.in, and bench/peers_mushy.cc for mushy (same lattice,
springs, damping, friction, time step, skin; see its top comment for the walls and the laws).
Each size runs LAMMPS, LIGGGHTS and mushy one after another, pinned to one core (taskset),
`--repeat` interleaved repetitions, and reports the median grain-steps per CPU second of the
loop: LAMMPS's "Loop time" x its "% CPU use"; LIGGGHTS prints no CPU share, so its process CPU
time minus that of a steps=0 run of the same size; mushy's thread CPU time of Engine3D::run().
A peer that is not installed is skipped with a message. Before timing, one untimed run of LAMMPS
(or LIGGGHTS) with a dump and one of mushy writing its positions check that the final positions
agree (largest difference printed). The last line gives the ratios, e.g.
    mushy/LAMMPS 7600: 1.62, 62400: 1.55

    bench/peers.py [--repeat 3] [--steps 2000] [--sides 20,40] [--core 1] [--mushy PATH]
                   [--no-check]

Measured numbers: bench/README.md ("Peers") and the top comment of bench/peers_mushy.cc.
"""
import argparse
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
INPUTS = {"LAMMPS": os.path.join(HERE, "peers", "lammps_spheres_walls.in"),
          "LIGGGHTS": os.path.join(HERE, "peers", "liggghts_spheres_walls.in")}
PROGRAMS = {"LAMMPS": "lmp", "LIGGGHTS": "liggghts"}


def run_cpu(cmd, cwd):
    """Runs cmd; returns (stdout, user + system CPU seconds of the process)."""
    with subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True) as p:
        out = p.stdout.read()
        _, status, usage = os.wait4(p.pid, 0)
        p.returncode = os.waitstatus_to_exitcode(status)
    if p.returncode != 0:
        sys.exit(f"peers.py: {' '.join(cmd)} failed ({p.returncode}):\n{out[-2000:]}")
    return out, usage.ru_utime + usage.ru_stime


def grains(side):
    return side * side * (side - 1)


def peer_cmd(peer, side, steps, extra=()):
    return [PROGRAMS[peer], "-in", INPUTS[peer], "-var", "side", str(side), "-var", "steps",
            str(steps), "-log", "none", *extra]


def time_peer(peer, side, steps, pin, tmp):
    """Loop CPU seconds of one peer run."""
    out, cpu = run_cpu(pin + peer_cmd(peer, side, steps), tmp)
    loop = re.search(r"Loop time of ([0-9.eE+-]+) on 1 procs for (\d+) steps with (\d+) atoms", out)
    if not loop or int(loop.group(3)) != grains(side):
        sys.exit(f"peers.py: unexpected {peer} output:\n{out[-2000:]}")
    if peer == "LAMMPS":
        share = re.search(r"([0-9.]+)% CPU use", out)
        return float(loop.group(1)) * (float(share.group(1)) / 100.0 if share else 1.0)
    _, cpu0 = run_cpu(pin + peer_cmd(peer, side, 0), tmp)
    return cpu - cpu0


def time_mushy(mushy, side, steps, pin, tmp, positions=None):
    cmd = pin + [mushy, "--side", str(side), "--steps", str(steps)]
    if positions:
        cmd += ["--positions", positions]
    out, _ = run_cpu(cmd, tmp)
    kv = dict(f.split("=", 1) for f in out.split())
    return float(kv["cpu_s"]), kv


def read_dump_last(path):
    """{id: (x, y, z)} of the last snapshot of a LAMMPS/LIGGGHTS custom dump (id x y z)."""
    lines = open(path).read().split("\n")
    starts = [k for k, l in enumerate(lines) if l.startswith("ITEM: TIMESTEP")]
    k = starts[-1]
    n = int(lines[k + 3])
    rows = (l.split() for l in lines[k + 9:k + 9 + n])
    return {int(r[0]): tuple(map(float, r[1:4])) for r in rows}


def check_positions(peer, mushy, side, steps, tmp):
    dump = os.path.join(tmp, f"{peer}_{side}.dump")
    mine = os.path.join(tmp, f"mushy_{side}.txt")
    run_cpu(peer_cmd(peer, side, steps, ["-var", "dump", "1", "-var", "dumpfile", dump]), tmp)
    time_mushy(mushy, side, steps, [], tmp, mine)
    theirs = read_dump_last(dump)
    ours = {int(r[0]): tuple(map(float, r[1:4])) for r in (l.split() for l in open(mine))}
    if theirs.keys() != ours.keys():
        sys.exit(f"peers.py: {peer} and mushy have different grains at side {side}")
    diff = max(abs(a - b) for k in theirs for a, b in zip(theirs[k], ours[k]))
    print(f"check {grains(side)}: largest |x_mushy - x_{peer}| after {steps} steps = {diff:.3g} m"
          f" (the grains move {steps * 1e-8 * 1e-4 * 2 ** 0.5:.3g} m)")
    return diff


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--sides", default="20,40", help="lattice sides (20: 7600 spheres, 40: 62400)")
    ap.add_argument("--core", type=int, default=1, help="the core taskset pins every run to")
    ap.add_argument("--mushy", default=None, help="peers_mushy binary (default: build/bin/)")
    ap.add_argument("--no-check", action="store_true", help="skip the positions check")
    a = ap.parse_args()
    sides = [int(s) for s in a.sides.split(",")]
    mushy = a.mushy or os.path.join(HERE, "..", "build", "bin", "peers_mushy")
    if not os.access(mushy, os.X_OK):
        sys.exit(f"peers.py: {mushy} not found: build it (cmake --build build --target peers_mushy)")
    mushy = os.path.abspath(mushy)
    peers = []
    for peer in ("LAMMPS", "LIGGGHTS"):
        if shutil.which(PROGRAMS[peer]):
            peers.append(peer)
        else:
            print(f"{peer}: '{PROGRAMS[peer]}' not installed (Debian package "
                  f"'{PROGRAMS[peer] if peer == 'LIGGGHTS' else 'lammps'}'), skipped")
    pin = ["taskset", "-c", str(a.core)] if shutil.which("taskset") else []
    if not pin:
        print("taskset not found: runs are not pinned")
    codes = peers + ["mushy"]
    times = {(c, s): [] for c in codes for s in sides}
    splits = {s: [] for s in sides}
    with tempfile.TemporaryDirectory(prefix="mushy_peers_") as tmp:
        if not a.no_check and peers:
            for s in sides:
                for peer in peers:
                    check_positions(peer, mushy, s, a.steps, tmp)
        for rep in range(a.repeat):
            for s in sides:
                order = codes if rep % 2 == 0 else codes[::-1]
                for c in order:
                    if c == "mushy":
                        cpu, kv = time_mushy(mushy, s, a.steps, pin, tmp)
                        splits[s].append(kv)
                    else:
                        cpu = time_peer(c, s, a.steps, pin, tmp)
                    times[(c, s)].append(cpu)
                    print(f"rep {rep + 1} {c:8s} {grains(s):7d} spheres: {cpu:8.3f} CPU s, "
                          f"{grains(s) * a.steps / cpu / 1e6:6.2f} M grain-steps/s", flush=True)
    rate = {k: grains(k[1]) * a.steps / statistics.median(v) for k, v in times.items()}
    print(f"\nmedians of {a.repeat} interleaved runs, {a.steps} steps, one core, per CPU second:")
    print(f"{'spheres':>8s} " + " ".join(f"{c:>10s}" for c in codes) + "   (M grain-steps/s)")
    for s in sides:
        print(f"{grains(s):8d} " + " ".join(f"{rate[(c, s)] / 1e6:10.2f}" for c in codes))
    for s in sides:
        kv = splits[s][len(splits[s]) // 2]
        print(f"mushy split at {grains(s)}: contact {kv['contact_pct']} %, integrate "
              f"{kv['integrate_pct']} %, neighbour {kv['neighbour_pct']} %, walls "
              f"{kv['walls_pct']} % (one run), {kv['bytes_per_grain']} B/grain")
    for peer in reversed(peers):
        print(f"mushy/{peer} " +
              ", ".join(f"{grains(s)}: {rate[('mushy', s)] / rate[(peer, s)]:.2f}" for s in sides))
    if "LAMMPS" not in peers:
        print("mushy/LAMMPS: LAMMPS not installed, no ratio")


if __name__ == "__main__":
    main()
