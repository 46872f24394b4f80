#!/usr/bin/env bash
# compacta and its peers (Box2D, Siconos, LAMMPS) on the same work, in one run on one machine
# (docs/performance.md). Builds compacta's benchmarks, builds the peers' programs from
# ../shared/peers in a scratch folder, runs every case REPS times with the codes interleaved,
# and writes
#   bench/results/<machine>-runs.csv   every run: case, code, repetition, key, value
#   bench/results/<machine>.csv        medians and the ratios against the targets
# then prints the ratio table.
#
#   scripts/bench-side-by-side.sh            the full set: about 20 minutes of runs on an idle
#                                            2-core machine (31 on the loaded VM of the last
#                                            table), plus the builds; then fills the Results
#                                            and Targets of docs/performance.md
#   QUICK=1 scripts/bench-side-by-side.sh    small cases only, one repetition (a few minutes);
#                                            leaves docs/performance.md alone
# What the full set runs, REPS = 3 times interleaved: the pile at N = 10^3 (settled window) and
# 10^4, 4.10^4 (collapse window) in both codes, the parallel and sequential sweeps at 10^4, the
# Siconos pile at N = 500; once: the shock compactions (SHOCK_REPS: their sweep counts are the
# same bits every time, only the wall time varies), Box2D's settled pile at 10^4 and the 10^6
# pile.
#
# Environment:
#   REPS=3            repetitions of every case (medians are reported)
#   SHOCK_REPS=1      repetitions of the shock compactions (at most REPS)
#   DOC=1             fill docs/performance.md from this run (default: 1 unless QUICK=1)
#   MACHINE=name      results file name (default: the host name)
#   PEERS=dir         the peers' folder (default: ../shared/peers next to the repository)
#   INSTALL_PEERS=1   apt-get install the peers' Debian packages when missing (as root):
#                     libbox2d-dev, python3-siconos libsiconos-mechanics-dev, lammps
#   SICONOS=1 LAMMPS=1 BOX2D=1 BIG=1 SHOCK=1   0 leaves that part out (BIG: the N = 10^6
#                     pile; SHOCK: both codes' shock compactions)
#   THREADS=2         threads of the parallel-sweep case
#   BUILD=dir         compacta build folder (default build/bench)
#   SHOCK_TOLERANCE, SHOCK_DT, SHOCK_MAX_SWEEPS, SHOCK_METHOD, SHOCK_ACCELERATION   the shock
#                     scenario's solver (default: the scenario defaults; e.g.
#                     SHOCK_ACCELERATION=none for plain Gauss-Seidel)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
QUICK=${QUICK:-0}
REPS=${REPS:-$([ "$QUICK" = 1 ] && echo 1 || echo 3)}
MACHINE=${MACHINE:-$(hostname -s)}
PEERS=${PEERS:-$root/../shared/peers}
BOX2D=${BOX2D:-1}; SICONOS=${SICONOS:-1}; LAMMPS=${LAMMPS:-1}; SHOCK=${SHOCK:-1}; BIG=${BIG:-$([ "$QUICK" = 1 ] && echo 0 || echo 1)}
THREADS=${THREADS:-2}
SHOCK_REPS=${SHOCK_REPS:-1}
DOC=${DOC:-$([ "$QUICK" = 1 ] && echo 0 || echo 1)}
build=${BUILD:-$root/build/bench}
work="$(mktemp -d /tmp/compacta-side-by-side.XXXXXX)"
results="$root/bench/results"
runs="$results/$MACHINE-runs.csv"
mkdir -p "$results"
log() { echo "[$(date +%H:%M:%S)] $*" >&2; }

# ---- Peers' packages -------------------------------------------------------------------------
have() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }
if [ "${INSTALL_PEERS:-0}" = 1 ]; then
  missing=()
  for p in libbox2d-dev python3-siconos libsiconos-mechanics-dev lammps; do have "$p" || missing+=("$p"); done
  if [ ${#missing[@]} -gt 0 ]; then
    SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
    log "installing ${missing[*]}"
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
  fi
fi
[ -d "$PEERS" ] || { log "no peers folder at $PEERS: compacta only"; BOX2D=0; SICONOS=0; LAMMPS=0; }
have libbox2d-dev || { [ "$BOX2D" = 1 ] && log "libbox2d-dev missing: Box2D left out"; BOX2D=0; }
have python3-siconos || { [ "$SICONOS" = 1 ] && log "python3-siconos missing: Siconos left out"; SICONOS=0; }
command -v lmp >/dev/null || { [ "$LAMMPS" = 1 ] && log "lammps missing: LAMMPS left out"; LAMMPS=0; }

# ---- Builds ----------------------------------------------------------------------------------
log "building compacta's benchmarks in $build"
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" -j2 --target compacta compacta-bench-pile compacta-bench-shock >/dev/null
for p in box2d siconos lammps; do [ -d "$PEERS/$p" ] && cp -r "$PEERS/$p" "$work/$p"; done
[ "$BOX2D" = 1 ] && (cd "$work/box2d" && ./build.sh >/dev/null)
[ "$SICONOS" = 1 ] && (cd "$work/siconos" && ./build.sh >/dev/null)
pile="$build/bench/compacta-bench-pile"

# ---- Recording -------------------------------------------------------------------------------
# record CASE CODE REP "key=value ..." appends one CSV row per key.
[ -f "$runs" ] && mv "$runs" "$runs.old"
echo "machine,case,code,rep,key,value" > "$runs"
record() {
  local case=$1 code=$2 rep=$3 line=$4 kv
  for kv in $line; do
    [[ "$kv" == *=* ]] || continue
    echo "$MACHINE,$case,$code,$rep,${kv%%=*},${kv#*=}" >> "$runs"
  done
}
# timed CMD...: runs CMD under /usr/bin/time, prints its stdout plus wall_s= and peak_rss_kib=.
timed() {
  local out="$work/timed.out" t="$work/timed.time"
  /usr/bin/time -f "wall_s=%e peak_rss_kib=%M" -o "$t" "$@" > "$out"
  echo "$(grep -E '=' "$out" | tail -n 1) $(cat "$t")"
}

# ---- The cases -------------------------------------------------------------------------------
# pile, as the Box2D peer documents it: 1500 steps, the last 500 timed ("settled"), and the first
# 60 steps, the last 30 timed ("collapse": the window both codes share at N >= 10^4, where
# compacta's pile does not settle at 8 sweeps, see docs/performance.md).
box2d_pile() {  # CASE REP N STEPS TIMED
  local l; l=$(timed "$work/box2d/bench_pile" "$3" "$4" 8 "$5" 0); record "$1" box2d "$2" "$l"
}
compacta_pile() {  # CASE REP N STEPS TIMED [extra args]
  local case=$1 rep=$2 n=$3 steps=$4 timed_steps=$5; shift 5
  local l; l=$(timed "$pile" --count "$n" --steps "$steps" --timed "$timed_steps" "$@")
  record "$case" "compacta" "$rep" "$l"
}
solver_keys() {  # the [solver] keys that SHOCK_* set; the others keep their defaults
  [ -n "${SHOCK_DT:-}" ] && echo "time_step = $SHOCK_DT"
  [ -n "${SHOCK_TOLERANCE:-}" ] && echo "tolerance = $SHOCK_TOLERANCE"
  [ -n "${SHOCK_MAX_SWEEPS:-}" ] && echo "max_sweeps = $SHOCK_MAX_SWEEPS"
  [ -n "${SHOCK_METHOD:-}" ] && echo "method = \"$SHOCK_METHOD\""
  [ -n "${SHOCK_ACCELERATION:-}" ] && echo "acceleration = \"$SHOCK_ACCELERATION\""
  return 0
}
shock_toml() {  # SIGMA -> a scenario file: the LAMMPS peer's deposit size, shock at sigma~
  cat > "$work/shock$1.toml" <<EOF
# bench/shock_scene.hpp: 1000 disks, L_x = 40 d, piston 2 % of the particle mass, no gravity
seed = 12345
[packing]
count = 1000
[box]
period_x = 80.0
[particles]
friction = 0.3
rolling_friction = 0.1
cohesion_force = 1.0
[piston]
mass_ratio = 0.02
[protocol]
kind = "shock"
stress = $1
# The default rest rule (settled: window means of the piston speed and stress, docs/formats.md);
# until 2026-12-23 this file scaled rest_velocity and rest_energy with the stress, which the
# settled rule no longer needs (measured: the same step of rest at sigma~ = 1 and 10).
[solver]
# compacta's default solver (docs/settings.md: eps = 1e-3, dt = 1e-2, the 1000-sweep cap,
# sequential sweeps with the Newton correction) unless SHOCK_* say otherwise (the table of
# 2026-12-16 ran eps = 1e-4, dt = 5e-3, no cap, plain Gauss-Seidel).
$(solver_keys)
[output]
series_interval = 1.0
profile_interval = 0.0
png = false
checkpoint_steps = 0
progress = false
EOF
  echo "$work/shock$1.toml"
}
compacta_shock() {  # CASE REP SIGMA
  local toml out l; toml=$(shock_toml "$3"); out="$work/shock_$3_$2"
  rm -rf "$out"
  l=$(timed "$build/apps/compacta" run "$toml" --out "$out")
  l="$l $(/usr/bin/python3 - "$out/summary.json" <<'EOF'
import json, sys
s = json.load(open(sys.argv[1]))
print(f"at_rest={int(s['at_rest'])} steps={s['steps']} sim_time={s['time']:.3f} "
      f"mean_sweeps={s['mean_sweeps']:.2f} steps_at_cap={s['steps_at_sweep_cap']} "
      f"max_sweeps={s['max_sweeps_in_a_step']} nu_final={s['final']['nu']:.5f} "
      f"z_final={s['final']['z']:.3f} solver_wall_s={s['wall_time_s']:.3f}")
EOF
)"
  record "$1" compacta "$2" "$l"
}
lammps_shock() {  # CASE REP SIGMA
  local d="$work/lammps" l
  [ -f "$d/deposit.data" ] || (cd "$d" && python3 gen_deposit.py 1000 12345 deposit.data >/dev/null)
  l=$(cd "$d" && timed lmp -in in.compaction -var sigt "$3" -var data deposit.data \
        -var tag "sig$3_$2" -var verify 0 -log "log.sig$3_$2" -screen none)
  l="$l $(grep '^RESULT' "$d/log.sig$3_$2" | sed 's/^RESULT //') $(awk '/^RESULT/{exit} /^Loop time/{s+=$4} END{printf "loop_s=%.2f", s}' "$d/log.sig$3_$2")"
  record "$1" lammps "$2" "$l"
}
siconos_pile() {  # CASE REP N STEPS TIMED
  local d="$work/siconos" l
  l=$(cd "$d" && OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 LD_PRELOAD=./no_graph_asserts.so \
        timed /usr/bin/python3 bench_pile.py "$3" "$4" "$5" 100 1e-4 0)
  record "$1" siconos "$2" "$l"
}

if [ "$QUICK" = 1 ]; then NS_COLLAPSE="10000"; else NS_COLLAPSE="10000 40000"; fi
log "machine $MACHINE, $REPS repetition(s), work folder $work"
for rep in $(seq 1 "$REPS"); do
  log "repetition $rep: pile N = 1000 (settled window)"
  [ "$BOX2D" = 1 ] && box2d_pile pile_settled_1000 "$rep" 1000 1500 500
  compacta_pile pile_settled_1000 "$rep" 1000 1500 500 --method strips
  for n in $NS_COLLAPSE; do
    log "repetition $rep: pile N = $n (collapse window)"
    [ "$BOX2D" = 1 ] && box2d_pile "pile_collapse_$n" "$rep" "$n" 60 30
    compacta_pile "pile_collapse_$n" "$rep" "$n" 60 30 --method strips
  done
  log "repetition $rep: parallel sweep, N = 10000, $THREADS threads"
  l=$(timed "$pile" --count 10000 --steps 60 --timed 30 --method strips --threads "$THREADS")
  record pile_collapse_10000_threads compacta "$rep" "$l"
  l=$(timed "$pile" --count 10000 --steps 60 --timed 30 --method sequential)
  record pile_collapse_10000_sequential compacta "$rep" "$l"
  if [ "$QUICK" != 1 ] && [ "$BOX2D" = 1 ] && [ "$rep" = 1 ]; then
    log "repetition $rep: Box2D pile N = 10000 (settled window, Box2D only)"
    box2d_pile pile_settled_10000 "$rep" 10000 1500 500
  fi
  if [ "$SICONOS" = 1 ]; then
    log "repetition $rep: Siconos and compacta, pile N = 500"
    siconos_pile pile_siconos_500 "$rep" 500 600 200
    compacta_pile pile_siconos_500 "$rep" 500 600 200 --method strips
  fi
  for s in $([ "$SHOCK" = 1 ] && [ "$rep" -le "$SHOCK_REPS" ] && echo 1 10); do
    log "repetition $rep: shock compaction sigma~ = $s"
    [ "$LAMMPS" = 1 ] && lammps_shock "shock_$s" "$rep" "$s"
    compacta_shock "shock_$s" "$rep" "$s"
  done
done
if [ "$BIG" = 1 ]; then
  log "pile scaling: N = 10^4 and 10^6 at the same depth (box 100 and 10^4 wide), once"
  l=$(timed "$pile" --count 1000000 --width 10000 --steps 60 --timed 30 --method strips)
  record pile_collapse_wide_1000000 compacta 1 "$l"
fi

log "summary"
doc=(); [ "$DOC" = 1 ] && doc=(--doc "$root/docs/performance.md")
/usr/bin/python3 "$root/bench/summarise.py" "$runs" "$results/$MACHINE.csv" "${doc[@]}"
log "raw runs: $runs; table: $results/$MACHINE.csv; peers' logs in $work"
