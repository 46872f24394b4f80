#!/usr/bin/env bash
# The ensemble behind the scenario defaults (docs/performance.md, "Solver variants and converged
# defaults"): the paper's smallest shock (N = 242, L_y/L_x = 1, M_p = 0.1 M, sigma~ = 1) for
# SEEDS packing seeds with the defaults (eps 1e-3, dt 1e-2), the old ones (1e-4, 5e-3) and the
# reference (1e-5, 5e-3), then the means, standard errors and paired differences.
#   scripts/converged-defaults.sh [OUT=out/converged] [SEEDS=20] [SIGMA=1]
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${OUT:-out/converged}; SEEDS=${SEEDS:-20}; SIGMA=${SIGMA:-1}
EXE=build/release/apps/compacta
mkdir -p "$OUT"
scenario() {  # NAME SEED TOL DT
  cat > "$OUT/$1.toml" <<T
seed = $2
[packing]
kind = "ballistic"
count = 242
[box]
aspect_ratio = 1.0
[particles]
friction = 0.3
rolling_friction = 0.1
cohesion_force = 1.0
[piston]
mass_ratio = 0.1
[protocol]
kind = "shock"
stress = $SIGMA
[solver]
time_step = $4
tolerance = $3
[output]
png = false
profile_interval = 0.0
series_interval = 1.0
checkpoint_steps = 0
progress = false
T
}
for s in $(seq 1 "$SEEDS"); do
  for cfg in "d1 1e-3 1e-2" "d0 1e-4 5e-3" "r 1e-5 5e-3"; do
    set -- $cfg
    n=${1}_s$s
    [ -f "$OUT/out_$n/summary.json" ] && continue
    scenario "$n" "$s" "$2" "$3"
    rm -rf "$OUT/out_$n"
    /usr/bin/time -f "%U %S" -o "$OUT/time_$n.txt" "$EXE" run "$OUT/$n.toml" --out "$OUT/out_$n" \
      > "$OUT/log_$n.txt" 2>&1
  done
done
/usr/bin/python3 bench/converged_defaults.py "$OUT"
