#!/usr/bin/env bash
# DDPGfD vs DDPG on sparse Hopper (TYPE3 k=1) and sparse peg insertion, same seed and env-step budget (~40 min in all).
# Usage: scripts/bench.sh ddpgfd [ENV_STEPS] [WALL_S_PER_RUN] [UPDATES_PER_ENV_STEP]
#        (defaults 30000 steps, 600 s a run, 1 update per env step; about 15-40 min in all;
#        SEED=N picks the seed of all four runs, default 1)
# Four runs, each the whole cluster (replay server, learner, one actor, evaluator, monitor) on
# loopback DDS: hopper-sparse3 with demos (ddpgfd) and without (ddpg), peg-insertion with demos
# and without. Each run stops at ENV_STEPS env steps or WALL_S_PER_RUN seconds. Writes
# runs/bench-ddpgfd/<run>.csv (monitor rows: dense eval return / success vs env steps and wall
# clock) and curves_*.png, and ends with
#   RESULT ddpgfd hopper_sparse3_demos=.. hopper_sparse3_nodemos=.. peg_demos_success=.. peg_nodemos_success=.. learner_updates_per_s=..
#          nets_bench_ddpg_updates_per_s=.. learner_vs_nets_bench=..
# (best evaluation round: mean dense return for Hopper, success rate for peg). Before the runs,
# nets_bench times one DDPG update alone on one core on the Hopper shapes (obs 11, act 3, 256-256,
# batch 256); learner_vs_nets_bench = the Hopper runs' mean learner updates/s / that figure (the
# learner shares the cores with the actors and is held by the rate limiter; DDPGfD's update also
# does twin critics and the n-step loss, DDPG's is the same work). Demonstration files
# are the shipped ones (demos/hopper-sparse3.h5, demos/peg-insertion.h5; demos/README.md); a run
# whose file is missing is reported as nan. Every run holds the same replay ratio (the replay server's
# rate limiter: samples_per_insert = UPDATES_PER_ENV_STEP × batch 256), so with and without
# demonstrations see the same updates per env step; actors run at low CPU priority.
set -euo pipefail
cd "$(dirname "$0")/../.."
steps=${1:-30000}
wall=${2:-600}
ratio=${3:-1}
spi=$((ratio * 256))
seed=${SEED:-1}  # SEED=2 scripts/bench.sh ddpgfd: the same four runs with another seed
build=${BUILD_DIR:-build}
cmake --build "$build" -j2 --target apprentice-learner apprentice-actor apprentice-replay-server apprentice-monitor nets_bench >/dev/null
bin=$build/bin
# The learner's update alone, on the Hopper shapes, before anything else of this script runs.
nb=$(OPENBLAS_NUM_THREADS=1 "$bin/nets_bench" ddpg --seconds 1 --repeats 3 | sed -n 's/^ddpg_updates_per_s=//p' || true)
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$PWD/deploy/cyclonedds-loopback.xml}
out=runs/bench-ddpgfd${SEED:+-seed$SEED}
mkdir -p "$out"
pids=()
cleanup() { for p in "${pids[@]:-}"; do [ -n "$p" ] && kill "$p" 2>/dev/null || true; done; }
trap cleanup EXIT

# column NAME of CSV file → its index (1-based)
col() { head -1 "$1" | tr ',' '\n' | grep -nx "$2" | cut -d: -f1; }

# run NAME CONFIG → best eval figure (column $3) and mean updates/s, as "best ups"
run() {
  local name=$1 config=$2 figure=$3 demos=$4
  if [ -n "$demos" ] && [ ! -f "$demos" ]; then
    echo "bench ddpgfd: $name skipped: no $demos" >&2
    echo "nan nan"; return
  fi
  local id="bench-ddpgfd-$name-$$" dir="$out/$name"
  rm -rf "$dir" "$out/$name.csv"; mkdir -p "$dir"
  local common=(--config "$config" --run "$id" --set "run.dir=$dir" --set "run.seed=$seed"
                --set "replay.tables.prioritized.samples_per_insert=$spi" --set "replay.tables.uniform.samples_per_insert=$spi"
                --set "learner.updates_per_env_step=$ratio")
  pids=()
  "$bin/apprentice-replay-server" "${common[@]}" >"$dir/replay.log" 2>&1 & pids+=($!)
  "$bin/apprentice-learner" "${common[@]}" >"$dir/learner.log" 2>&1 & pids+=($!)
  nice -n 15 "$bin/apprentice-actor" "${common[@]}" >"$dir/actor.log" 2>&1 & pids+=($!)
  nice -n 10 "$bin/apprentice-actor" --eval "${common[@]}" >"$dir/evaluator.log" 2>&1 & pids+=($!)
  "$bin/apprentice-monitor" --run "$id" --plain --csv "$out/$name.csv" >/dev/null 2>&1 & pids+=($!)
  local start=$SECONDS
  while [ $((SECONDS - start)) -lt "$wall" ]; do
    sleep 5
    [ -s "$out/$name.csv" ] || continue
    local s; s=$(tail -1 "$out/$name.csv" | cut -d, -f"$(col "$out/$name.csv" env_steps)")
    [ "${s%.*}" -ge "$steps" ] 2>/dev/null && break
  done
  cleanup; wait 2>/dev/null || true
  local c; c=$(col "$out/$name.csv" "$figure"); local u; u=$(col "$out/$name.csv" updates_per_s)
  awk -F, -v c="$c" -v u="$u" 'NR > 1 { if ($c > best || best == "") best = $c; if ($u > 0) { s += $u; n++ } }
       END { printf "%s %s\n", (best == "" ? "nan" : best), (n ? s / n : "nan") }' "$out/$name.csv"
}

read -r hd hdu < <(run hopper-sparse3-demos configs/hopper-sparse3-ddpgfd.yaml eval_return demos/hopper-sparse3.h5)
read -r hn hnu < <(run hopper-sparse3-nodemos configs/hopper-sparse3-ddpg.yaml eval_return "")
read -r pd pdu < <(run peg-demos configs/peg-insertion-ddpgfd.yaml eval_success demos/peg-insertion.h5)
read -r pn pnu < <(run peg-nodemos configs/peg-insertion-ddpg.yaml eval_success "")

for pair in "hopper-sparse3-demos hopper-sparse3-nodemos eval_return hopper" "peg-demos peg-nodemos eval_success peg"; do
  set -- $pair
  csvs=(); labels=()
  for r in "$1" "$2"; do [ -s "$out/$r.csv" ] && { csvs+=(--csv "$out/$r.csv"); labels+=(--label "$r"); }; done
  [ ${#csvs[@]} -gt 0 ] && "$bin/apprentice-monitor" plot "${csvs[@]}" "${labels[@]}" --y "$3" \
    --out "$out/curves_$4.png" --title "$4: $3" >/dev/null 2>&1 || true
done
ups=$(printf '%s\n' "$hdu" "$hnu" "$pdu" "$pnu" | awk '$1 != "nan" { s += $1; n++ } END { printf "%.1f", n ? s / n : 0 }')
hups=$(printf '%s\n' "$hdu" "$hnu" | awk '$1 != "nan" { s += $1; n++ } END { printf "%.1f", n ? s / n : 0 }')
vs=$(awk -v u="$hups" -v b="${nb:-0}" 'BEGIN { if (b > 0 && u > 0) printf "%.2f", u / b; else print "nan" }')
echo "runs, CSV and PNG in $out (budget $steps env steps, ${wall} s a run)"
echo "learner updates/s on the Hopper shapes: DDPGfD $hdu, DDPG $hnu (mean $hups) vs nets_bench DDPG update alone ${nb:-nan}: $vs"
echo "RESULT ddpgfd hopper_sparse3_demos=$hd hopper_sparse3_nodemos=$hn peg_demos_success=$pd peg_nodemos_success=$pn learner_updates_per_s=$ups nets_bench_ddpg_updates_per_s=${nb:-nan} learner_vs_nets_bench=$vs"
