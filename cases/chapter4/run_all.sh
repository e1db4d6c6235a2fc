#!/usr/bin/env bash
# The thesis's chapter 4 matrix: 3D spheroids (alpha 1.67, to 25 %) at 293, 589 and 921 grains
# and solid fractions 30 % and 40 %, then the 2D companion of 148 ellipses at 80 %. Each run
# goes to results/<name>/ (alignment against reduction, the (r, z) distribution, snapshots of
# the section through the axis, results.h5 + results.xdmf with one glyph per grain).
# Usage: cases/chapter4/run_all.sh [extra mushy --set options...]   (from the repository root,
# after scripts/build). The 921-grain runs take the longest (tens of minutes each on one core).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
mushy="${MUSHY:-build/bin/mushy}"
for count in 293 589 921; do
  for phi in 30 40; do
    "$mushy" run "$here/spheroids_3d.toml" --set grains.count=$count \
      --set "grains.solid_fraction=${phi}%" --set "run.name=spheroids_3d_${count}_${phi}" "$@"
  done
done
"$mushy" run "$here/ellipses_2d.toml" "$@"
