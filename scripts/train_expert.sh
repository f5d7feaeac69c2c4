#!/usr/bin/env bash
# Trains a dense-reward expert with the project's own learner over the cluster and records
# imperfect demonstrations from it — the way POfD's demonstrations were made (an expert trained
# on the dense reward, then a few of its trajectories, imperfect by noise or an early snapshot).
#
#   scripts/train_expert.sh TASK [STEPS]
#     TASK    a dense task with a config configs/TASK-ppo.yaml, -td3.yaml or -ddpg.yaml
#             (hopper, inverted-pendulum)
#     STEPS   env steps of training (default 600000)
#   Environment:
#     EPISODES     episodes to record (default 3)
#     NOISE        Gaussian action noise σ while recording, in half action ranges (default 0.1)
#     SPARSE_TASK  the task to record on (default TASK); e.g. hopper-sparse3 records the dense
#                  expert on the sparse variant, both rewards stored
#     OUT          output file (default demos/$SPARSE_TASK.h5)
#     TRUNCATE     cut recorded episodes after this many steps (default 0: never)
#     ACTORS_PER_CORE, CORES   passed to launch_cluster.sh (defaults 1, all)
#
# Steps: runs scripts/launch_cluster.sh with the config (the same processes as any run) until
# STEPS env steps; each time the evaluator's return beats the best so far it saves the newest
# policy weights (`apprentice-ctl snapshot`) as runs/<run>/expert-best.snap (and every snapshot
# as expert-v<version>.snap, so an earlier and weaker one can be recorded too); then records
# EPISODES episodes from the best one with `apprentice-demos record` and prints their returns.
# Runtime: hopper 600k steps ≈ 15–25 min on 2 cores. Exit codes: 0 done, 1 training or
# recording failed, 2 usage.
set -euo pipefail
cd "$(dirname "$0")/.."
usage() { sed -n '2,26p' "$0" | sed 's/^# \{0,1\}//'; }
[[ "${1:-}" == -h || "${1:-}" == --help ]] && { usage; exit 0; }
TASK=${1:-}
[[ -n "$TASK" ]] || { usage >&2; exit 2; }
STEPS=${2:-600000}
[[ "$STEPS" =~ ^[1-9][0-9]*$ ]] || { echo "train_expert.sh: STEPS must be a positive integer" >&2; exit 2; }
BIN=build/bin
EPISODES=${EPISODES:-3}
NOISE=${NOISE:-0.1}
SPARSE_TASK=${SPARSE_TASK:-$TASK}
OUT=${OUT:-demos/$SPARSE_TASK.h5}
TRUNCATE=${TRUNCATE:-0}
CONFIG=""
for algo in ppo td3 ddpg; do
  [[ -f "configs/$TASK-$algo.yaml" ]] && { CONFIG="configs/$TASK-$algo.yaml"; break; }
done
[[ -n "$CONFIG" ]] || { echo "train_expert.sh: no configs/$TASK-ppo.yaml, -td3.yaml or -ddpg.yaml" >&2; exit 2; }
scripts/setup.sh || { echo "train_expert.sh: setup failed" >&2; exit 1; }
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$PWD/deploy/cyclonedds-loopback.xml}
RUN="expert-$TASK-$$"
DIR="runs/$RUN"
rm -rf "$DIR"; mkdir -p runs
echo "train_expert: training $TASK with $CONFIG for $STEPS env steps (run $RUN, in $DIR)"
scripts/launch_cluster.sh --config "$CONFIG" --name "$RUN" --steps "$STEPS" --seconds 0 --no-setup \
  --actors-per-core "${ACTORS_PER_CORE:-1}" --cores "${CORES:-$(nproc)}" >"$DIR.launch.log" 2>&1 &
LAUNCH=$!
# SIGTERM, not SIGINT: a job started with & in a script ignores SIGINT, so the launcher would run on.
trap 'kill -TERM $LAUNCH 2>/dev/null || true; wait $LAUNCH 2>/dev/null || true' EXIT

# Best evaluation return so far in the monitor CSV, and the env steps of the last row.
csv_best() { awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "eval_return") r = i; if ($i == "eval_episodes") e = i; if ($i == "env_steps") s = i } next }
  { steps = $s } $e > 0 && (b == "" || $r > b) { b = $r } END { printf "%s %s\n", (b == "" ? "nan" : b), (steps == "" ? 0 : steps) }' "$1"; }
best=nan
next_report=$((SECONDS + 30))
while kill -0 "$LAUNCH" 2>/dev/null; do
  sleep 5
  [[ -s "$DIR/monitor.csv" ]] || continue
  read -r b steps < <(csv_best "$DIR/monitor.csv")
  if [[ "$b" != nan ]] && { [[ "$best" == nan ]] || awk -v a="$b" -v c="$best" 'BEGIN { exit !(a > c) }'; }; then
    if "$BIN/apprentice-ctl" --run "$RUN" snapshot --out "$DIR/expert-new.snap" --timeout 10 >/dev/null 2>&1; then
      best=$b
      mv "$DIR/expert-new.snap" "$DIR/expert-best.snap"
      cp "$DIR/expert-best.snap" "$DIR/expert-at-$steps.snap"
      echo "train_expert: $steps env steps: new best evaluation return $best, saved $DIR/expert-best.snap"
    fi
  fi
  if [[ $SECONDS -ge $next_report ]]; then
    next_report=$((SECONDS + 30))
    echo "train_expert: $steps env steps, best evaluation return $best"
  fi
done
trap - EXIT
status=0
wait "$LAUNCH" || status=$?
tail -n 2 "$DIR.launch.log"
[[ $status == 0 ]] || { echo "train_expert.sh: the training run failed (exit $status); see $DIR.launch.log and $DIR/logs" >&2; exit 1; }
[[ -f "$DIR/expert-best.snap" ]] || { echo "train_expert.sh: no evaluation round finished, nothing to record" >&2; exit 1; }
echo "train_expert: recording $EPISODES episodes of $SPARSE_TASK from $DIR/expert-best.snap (best evaluation return $best, action noise $NOISE)"
"$BIN/apprentice-demos" record --config "$CONFIG" --task "$SPARSE_TASK" --policy "$DIR/expert-best.snap" \
  --episodes "$EPISODES" --action-noise "$NOISE" --truncate-steps "$TRUNCATE" --seed 1 --out "$OUT"
"$BIN/apprentice-demos" info "$OUT"
