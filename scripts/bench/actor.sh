#!/usr/bin/env bash
# Actor env steps/s with policy inference (Hopper, 256-256, K = 1, 8, 32) beside raw mj_step.
# One actor process with a real policy forward pass per batched step and chunk publication
# (no subscriber: actor.wait_for_replay_s 0), against the raw MuJoCo rate of the same model and
# frame_skip measured in the same run; then 1 vs 2 actor processes pinned to the 2 cores. Usage: bench.sh actor [STEPS]
set -euo pipefail
cd "$(dirname "$0")/../.."
steps=${1:-60000}
cmake --build build -j2 --target apprentice-actor actor_raw_step_bench >/dev/null
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
run="bench-actor-$$"

config() {  # K -> config file
  cat >"$tmp/actor-$1.yaml" <<YAML
run: {name: $run, seed: 1}
task: {name: hopper}
algorithm: ddpg
policy: {hidden: [256, 256]}
actor: {envs: $1, chunk_length: 32, initial: initial, wait_for_replay_s: 0, noise: {type: gaussian, scale: 0.1}}
YAML
  echo "$tmp/actor-$1.yaml"
}

actor_rate() {  # K [CPU] -> env steps/s
  local cpu_args=()
  [ $# -ge 2 ] && cpu_args=(--cpu "$2")
  OPENBLAS_NUM_THREADS=1 build/bin/apprentice-actor --config "$(config "$1")" --max-steps "$steps" \
    --id "bench-$1-${2:-x}" "${cpu_args[@]}" 2>&1 | sed -nE 's/.*steps_per_s=([0-9.]+).*/\1/p'
}

raw_rate() { build/bin/actor_raw_step_bench --model hopper --frame-skip 4 --seconds 2 | sed -E 's/env_steps_per_s=//'; }
median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2 ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2)}'; }

# Each ratio is the median of 3 (raw, actor) pairs measured back to back, so load from other
# processes on the machine hits both sides of a pair alike.
declare -A ratio
for k in 1 8 32; do
  : >"$tmp/ratios"
  for rep in 1 2 3; do
    raw=$(raw_rate)
    act=$(actor_rate "$k")
    awk -v a="$act" -v b="$raw" 'BEGIN {printf "%.4f\n", a / b}' >>"$tmp/ratios"
    echo "K=$k rep $rep: actor $act env steps/s, raw mj_step (hopper, frame_skip 4) $raw env steps/s"
  done
  ratio[$k]=$(median <"$tmp/ratios" | awk '{printf "%.2f", $1}')
  echo "actor K=$k: median ratio to raw ${ratio[$k]}"
done
# Scaling: one pinned actor, then two at once on the two cores (K = 8).
single=$(actor_rate 8 0)
actor_rate 8 0 >"$tmp/p0" &
actor_rate 8 1 >"$tmp/p1" &
wait
both=$(awk '{s += $1} END {print s}' "$tmp/p0" "$tmp/p1")
scaling=$(awk -v a="$both" -v b="$single" 'BEGIN {printf "%.2f", a / b}')
echo "1 actor: $single env steps/s; 2 actors: $both env steps/s (scaling $scaling)"
echo "RESULT actor ratio_vs_raw_k1=${ratio[1]} ratio_vs_raw_k8=${ratio[8]} ratio_vs_raw_k32=${ratio[32]} scaling_2_procs=$scaling"
