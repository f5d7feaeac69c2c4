#!/usr/bin/env bash
# POfD (PPO, TRPO) vs PPO vs GAIL on sparse Hopper (TYPE3) and sparse InvertedDoublePendulum (TYPE4) from one demonstration: dense return vs env steps.
# In process (build/tests/.. pofd_bench, no DDS): for each task a PPO demonstrator is trained on
# the dense task and ONE greedy episode of it is recorded (an imperfect demonstration); then
# pofd-ppo, pofd-trpo, ppo and gail train on the sparse task from that same file, with the same
# seed, batch and budget. final = mean greedy dense return (5 episodes each) of the last 5
# evaluations. Curves: $OUT/<task>.csv and .png. The figures are compared with POfD's table
# (Kang et al. 2018); the budgets here are far below the paper's, and one seed only.
# Runtime on this 2-core host: about 16 min at the defaults (500k steps per method).
# Usage: bench.sh pofd [STEPS] [EXPERT_STEPS] [OUT]
set -euo pipefail
cd "$(dirname "$0")/../.."
steps=${1:-500000}
expert_steps=${2:-300000}
out=${3:-runs/bench-pofd}
build=${APPRENTICE_BUILD_DIR:-build}  # bench.sh builds in build/; override to iterate elsewhere
cmake --build "$build" -j2 --target pofd_bench >/dev/null
bench=$build/bin/pofd_bench
mkdir -p "$out"
declare -A final
for task in hopper-sparse3 inverted-double-pendulum-sparse4; do
  echo "== $task: $steps steps per method, demonstrator $expert_steps dense PPO steps"
  "$bench" --task "$task" --steps "$steps" --expert-steps "$expert_steps" --out "$out" | tee "$out/$task.log"
  line=$(grep '^BENCH ' "$out/$task.log" | tail -1)
  for kv in $line; do
    case $kv in *=*) final[$task.${kv%%=*}]=${kv#*=} ;; esac
  done
done
echo
echo "POfD's table (Kang et al. 2018; 1-5M steps, returns measured on the dense reward):"
echo "  Hopper                  demonstration 793.86   expert 3571.38   POfD 3652.23 ± 263.62"
echo "  InvertedDoublePendulum  demonstration 520.23   expert 8399.86   POfD 9116.08 ± 1290.74"
echo "Here ($steps steps per method, one demonstration each):"
for task in hopper-sparse3 inverted-double-pendulum-sparse4; do
  printf '  %-32s demo %-8s pofd-ppo %-8s pofd-trpo %-8s ppo %-8s gail %-8s\n' "$task" \
    "${final[$task.demo]}" "${final[$task.pofd-ppo]}" "${final[$task.pofd-trpo]}" "${final[$task.ppo]}" "${final[$task.gail]}"
done
echo "curves: $out/hopper-sparse3.png $out/inverted-double-pendulum-sparse4.png (CSV beside them)"
echo "RESULT pofd hopper_pofd=${final[hopper-sparse3.pofd-ppo]} hopper_ppo=${final[hopper-sparse3.ppo]}" \
  "hopper_gail=${final[hopper-sparse3.gail]} idp_pofd=${final[inverted-double-pendulum-sparse4.pofd-ppo]}" \
  "idp_ppo=${final[inverted-double-pendulum-sparse4.ppo]} steps=$steps"
