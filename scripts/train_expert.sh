#!/usr/bin/env bash
# Trains a dense-reward expert with the project's own learner and records imperfect
# demonstrations from it — the way POfD's demonstrations were made (an expert trained on the
# dense reward, then a few of its trajectories, imperfect by noise or an early checkpoint).
#
#   scripts/train_expert.sh TASK [STEPS] [BUILD_DIR]
#     TASK       a dense task with a config configs/TASK-td3.yaml or configs/TASK-ddpg.yaml
#                (inverted-pendulum; hopper once configs/hopper-td3.yaml exists)
#     STEPS      env steps of training (default 200000)
#   Environment: EPISODES (3), NOISE (0.1), SPARSE_TASK (the task to record on; default TASK,
#   e.g. SPARSE_TASK=hopper-sparse3 records the hopper expert on the sparse variant, both
#   rewards stored), OUT (demos/$SPARSE_TASK.h5), EARLY_AFTER_S (also snapshot after this many
#   seconds of training, default 120, saved as runs/<run>/expert-early.snap; record from it with
#   apprentice-demos record --policy runs/<run>/expert-early.snap for weaker demonstrations).
#
# Steps: starts apprentice-replay-server, apprentice-actor (training) and apprentice-learner
# for the run, waits until the replay server has seen STEPS env steps (or the learner exits),
# saves the newest weights with `apprentice-ctl --run RUN snapshot --out runs/RUN/expert.snap`,
# stops the run, and records EPISODES episodes with
# `apprentice-demos record --config CONFIG --task SPARSE_TASK --policy SNAP --action-noise NOISE`.
# Status: written against learner/README.md, actor/main.cc and tools/ctl_main.cc; NOT yet run
# end to end (no trained expert was available when the demos were shipped).
set -euo pipefail
cd "$(dirname "$0")/.."
TASK=${1:?usage: scripts/train_expert.sh TASK [STEPS] [BUILD_DIR]}
STEPS=${2:-200000}
BUILD=${3:-build}
BIN="$BUILD/bin"
EPISODES=${EPISODES:-3}
NOISE=${NOISE:-0.1}
SPARSE_TASK=${SPARSE_TASK:-$TASK}
OUT=${OUT:-demos/$SPARSE_TASK.h5}
EARLY_AFTER_S=${EARLY_AFTER_S:-120}
CONFIG=""
for algo in td3 ddpg; do
  [[ -f "configs/$TASK-$algo.yaml" ]] && { CONFIG="configs/$TASK-$algo.yaml"; break; }
done
[[ -n "$CONFIG" ]] || { echo "train_expert.sh: no configs/$TASK-td3.yaml or -ddpg.yaml" >&2; exit 2; }
for b in apprentice-replay-server apprentice-actor apprentice-learner apprentice-ctl apprentice-demos; do
  [[ -x "$BIN/$b" ]] || { echo "train_expert.sh: $BIN/$b not built" >&2; exit 2; }
done
RUN="expert-$TASK-$$"
DIR="runs/$RUN"
mkdir -p "$DIR"
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$PWD/deploy/cyclonedds-loopback.xml}
COMMON=(--config "$CONFIG" --run "$RUN" --set "run.dir=$DIR" --set "budget.env_steps=$STEPS")
PIDS=()
cleanup() { for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null || true; done; wait 2>/dev/null || true; }
trap cleanup EXIT
"$BIN/apprentice-replay-server" "${COMMON[@]}" >"$DIR/replay.log" 2>&1 & PIDS+=($!)
"$BIN/apprentice-learner" "${COMMON[@]}" >"$DIR/learner.log" 2>&1 & LEARNER=$!; PIDS+=($LEARNER)
"$BIN/apprentice-actor" "${COMMON[@]}" --max-steps "$STEPS" >"$DIR/actor.log" 2>&1 & ACTOR=$!; PIDS+=($ACTOR)
"$BIN/apprentice-actor" "${COMMON[@]}" --eval --id evaluator >"$DIR/evaluator.log" 2>&1 & PIDS+=($!)
echo "training $TASK for $STEPS env steps (run $RUN, logs in $DIR)"
early_done=0
start=$(date +%s)
while kill -0 "$ACTOR" 2>/dev/null && kill -0 "$LEARNER" 2>/dev/null; do
  sleep 10
  # An early snapshot (a weaker demonstrator, the "early checkpoint" kind of imperfection).
  if [[ $early_done == 0 ]] && (( $(date +%s) - start > EARLY_AFTER_S )); then
    "$BIN/apprentice-ctl" --run "$RUN" snapshot --out "$DIR/expert-early.snap" --timeout 10 && early_done=1 || true
  fi
done
"$BIN/apprentice-ctl" --run "$RUN" snapshot --out "$DIR/expert.snap" --timeout 30
"$BIN/apprentice-ctl" --run "$RUN" stop --timeout 5 || true
echo "recording $EPISODES episodes of $SPARSE_TASK from $DIR/expert.snap (action noise $NOISE)"
"$BIN/apprentice-demos" record --config "$CONFIG" --task "$SPARSE_TASK" --policy "$DIR/expert.snap" \
  --episodes "$EPISODES" --action-noise "$NOISE" --seed 1 --out "$OUT"
"$BIN/apprentice-demos" info "$OUT"
