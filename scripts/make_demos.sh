#!/usr/bin/env bash
# Regenerates every shipped demonstration set under demos/ with the project's own tool
# (apprentice-demos script: Ceres shooting MPC, Ceres IK insertion script, analytic classic
# controllers), imperfect by action noise. Deterministic on one machine: same seeds, same files.
#   scripts/make_demos.sh [BUILD_DIR] [TASK ...]     (default build dir: build; default: all)
# Each command is also listed in demos/README.md. hopper-sparse3 is recorded from the shipped
# dense-Hopper expert demos/experts/hopper-ppo.snap (trained by scripts/train_expert.sh hopper;
# training a new one gives a different expert, recording from this one gives the same episodes,
# up to the last bits another CPU's BLAS kernel changes: tests/demos/demos_cli_test.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build}
shift || true
DEMOS="$BUILD/bin/apprentice-demos"
[[ -x "$DEMOS" ]] || { echo "make_demos.sh: $DEMOS not built (cmake --build $BUILD --target apprentice-demos)" >&2; exit 2; }

declare -A CMD=(
  [inverted-double-pendulum-sparse4]="script --task inverted-double-pendulum-sparse4 --episodes 3 --noise 0.05 --seed 1"
  [inverted-pendulum]="script --task inverted-pendulum --episodes 2 --noise 0.3 --seed 1"
  [reacher-sparse1]="script --task reacher-sparse1 --episodes 5 --noise 0.1 --seed 1"
  [cartpole-sparse2]="script --task cartpole-sparse2 --episodes 3 --noise 0.9 --seed 1"
  [mountaincar-sparse1]="script --task mountaincar-sparse1 --episodes 3 --noise 1.0 --seed 1"
  [peg-insertion]="script --task peg-insertion --episodes 5 --noise 0.1 --seed 1"
  [clip-insertion]="script --task clip-insertion --episodes 5 --noise 0.05 --seed 1"
  [inverted-pendulum-sparse2]="script --task inverted-pendulum-sparse2 --episodes 2 --noise 0.3 --truncate-steps 400 --seed 1"
  [ddpgfd/peg-insertion]="script --task peg-insertion --episodes 5 --noise 0.1 --seed 1"
  [ddpgfd/clip-insertion]="script --task clip-insertion --episodes 20 --noise 0.05 --seed 1"
  [ddpgfd/peg-insertion-hard]="script --task peg-insertion-hard --episodes 5 --noise 0.1 --seed 1"
  [ddpgfd/clip-insertion-hard]="script --task clip-insertion-hard --episodes 5 --noise 0.15 --seed 1"
  [hopper-sparse3]="record --config configs/hopper-ppo.yaml --task hopper-sparse3 --policy demos/experts/hopper-ppo.snap --episodes 3 --action-noise 0.1 --seed 1"
)
ORDER=(inverted-double-pendulum-sparse4 inverted-pendulum reacher-sparse1 cartpole-sparse2
       mountaincar-sparse1 peg-insertion clip-insertion inverted-pendulum-sparse2 hopper-sparse3
       ddpgfd/peg-insertion ddpgfd/clip-insertion ddpgfd/peg-insertion-hard ddpgfd/clip-insertion-hard)
TASKS=("$@")
[[ ${#TASKS[@]} -gt 0 ]] || TASKS=("${ORDER[@]}")
mkdir -p demos demos/ddpgfd
for task in "${TASKS[@]}"; do
  [[ -n "${CMD[$task]:-}" ]] || { echo "make_demos.sh: no recipe for '$task'" >&2; exit 2; }
  echo "== $task"
  # shellcheck disable=SC2086
  "$DEMOS" ${CMD[$task]} --out "demos/$task.h5"
done
