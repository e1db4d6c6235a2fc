#!/usr/bin/env bash
# Runs the default case end to end and prints where its time goes, from results.h5.
# Builds nothing: it uses build/bin/mushy (or $MUSHY_BIN) as it is.
#
#   bench/run_default.sh [--quick] [--name NAME] [--set key=value ...]
#   bench/run_default.sh --report results/NAME      (only read an existing run)
#
#   --quick        stroke.final_reduction=10%, stroke.increments=10 and output.frames_at=[0%,5%,10%]
#                  (a fifth of the stroke)
#   --name NAME    run.name (default bench_default, or bench_quick with --quick)
#   --set k=v      passed through to `mushy run` (repeatable; after the script's own --set)
#
# Shares are of the whole run: the wall clock of the `mushy run` process (start-up, packing,
# stroke, plots); they are also given as shares of the stroke (sum of /metrics/wall_total).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/.." && pwd)"
mushy="${MUSHY_BIN:-$root/build/bin/mushy}"
case_file="cases/plane_strain_capsule.toml"

quick=0
name=""
report_only=""
sets=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --quick) quick=1; shift ;;
    --name) name="${2:?--name needs a value}"; shift 2 ;;
    --set) sets+=(--set "${2:?--set needs key=value}"); shift 2 ;;
    --set=*) sets+=(--set "${1#--set=}"); shift ;;
    --report) report_only="${2:?--report needs a run directory}"; shift 2 ;;
    -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
    *) echo "run_default.sh: unknown argument '$1' (allowed: --quick, --name NAME, --set key=value, --report DIR)" >&2
       exit 2 ;;
  esac
done

if ! command -v h5dump >/dev/null; then
  echo "run_default.sh: h5dump not found (install hdf5-tools)" >&2
  exit 2
fi

cd "$root"
wall=""
if [[ -z "$report_only" ]]; then
  if [[ ! -x "$mushy" ]]; then
    echo "run_default.sh: $mushy is not built (cmake --build build --target mushy), or set MUSHY_BIN" >&2
    exit 2
  fi
  [[ -n "$name" ]] || name=$([[ $quick == 1 ]] && echo bench_quick || echo bench_default)
  args=(run "$case_file" --set "run.name=$name")
  # (the case's frames at 25 % and 50 % would lie beyond a 10 % stroke)
  [[ $quick == 1 ]] && args+=(--set "stroke.final_reduction=10%" --set "stroke.increments=10"
                              --set "output.frames_at=[0%,5%,10%]")
  args+=("${sets[@]+"${sets[@]}"}")
  # A run.name or run.output_dir given with --set decides where the results go.
  out_dir="results"
  for ((k = 1; k < ${#args[@]}; ++k)); do
    case "${args[$k]}" in
      run.name=*) name="${args[$k]#run.name=}" ;;
      run.output_dir=*) out_dir="${args[$k]#run.output_dir=}" ;;
    esac
  done
  echo "+ $mushy ${args[*]}"
  t0=$(date +%s.%N)
  "$mushy" "${args[@]}"
  t1=$(date +%s.%N)
  wall=$(python3 -c "print($t1 - $t0)")
  run_dir="$out_dir/$name"
else
  run_dir="$report_only"
fi

h5="$run_dir/results.h5"
[[ -f "$h5" ]] || { echo "run_default.sh: no $h5" >&2; exit 1; }

export HDF5_USE_FILE_LOCKING=FALSE
metrics=(increment dem_steps wall_fem wall_dem wall_transport wall_total dem_time_neighbour
         dem_time_contact dem_time_liquid dem_time_integrate dem_time_total contacts
         contact_evaluations contact_failures)
dump_args=()
for m in "${metrics[@]}"; do dump_args+=(-d "/metrics/$m"); done
{
  h5dump "${dump_args[@]}" "$h5"
  h5dump -a /setup/grain_count -a /setup/packing/wall_time -a /status -a /mode "$h5"
} | python3 "$here/h5dump_report.py" --wall "${wall:-nan}" --file "$h5"
