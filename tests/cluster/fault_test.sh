#!/usr/bin/env bash
# Faults a cluster must survive. In a small DDPGfD run on the default task (demos shipped), the
# replay server, the learner, the evaluator and an actor are each killed with SIGKILL and the
# replay server is stopped (SIGSTOP) for a few seconds: the launcher restarts each from its
# checkpoint, logs the cause, and the run reaches its budget with exit 0, the replay holding the
# demonstrations exactly once, learner updates not going back by more than a checkpoint
# interval's worth, every acknowledged step accounted for (inserted, rejected or counted as lost,
# within what the replay kill can leave in its DDS reader), and no process left behind. Then the
# launcher itself is killed with SIGKILL: every child must stop by itself within a few seconds.
#   fault_test.sh SOURCE_DIR
set -uo pipefail
cd "$1"
name=fault-test-$$
log=$(mktemp)
cleanup() { pkill -KILL -f -- "run.name=$name" 2>/dev/null; rm -rf "runs/$name" "runs/$name-2" "$log"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; tail -n 40 "$log"; for f in runs/"$name"/logs/*.log; do echo "--- $f"; tail -n 8 "$f"; done; exit 1; }
pid_of() { pgrep -f -- "run.name=$name .*--id $1( |\$)" | head -n 1; }
wait_for() {  # seconds condition...
  local n=$1; shift
  for _ in $(seq "$n"); do "$@" && return 0; sleep 1; done
  return 1
}
rows() { [ -s "runs/$name/monitor.csv" ] && echo $(($(wc -l <"runs/$name/monitor.csv") - 1)) || echo 0; }
col() {  # column name -> value in the last monitor row
  awk -F, -v c="$1" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == c) k = i } END { print (k ? $k : "") }' \
    <(head -n 1 "runs/$name/monitor.csv"; tail -n 1 "runs/$name/monitor.csv")
}
overrides=(--set learner.checkpoint.every_s=4 --set replay.checkpoint.every_s=4 --set learner.pretrain.steps=200
           --set replay.tables.prioritized.min_size_to_sample=200)

scripts/launch_cluster.sh --no-setup --config configs/inverted-pendulum-sparse2-ddpgfd.yaml --name "$name" --cores 1 --set budget.wall_s=95 "${overrides[@]}" >"$log" 2>&1 &
launcher=$!
wait_for 60 test -s "runs/$name/checkpoints/replay.ckpt" || fail "no replay checkpoint after 60 s"
kill -KILL "$(pid_of replay)" || fail "no replay server to kill"
wait_for 30 grep -q "the replay-server died (signal KILL); restarting it" "$log" || fail "the replay server was not restarted"
wait_for 30 test -s "runs/$name/checkpoints/learner.ckpt" || fail "no learner checkpoint"
sleep 3
updates_before=$(col learner_updates | cut -d. -f1) rate=$(col updates_per_s | cut -d. -f1)
version_before=$(col policy_version | cut -d. -f1)
rows_before=$(rows)
kill -KILL "$(pid_of learner)" || fail "no learner to kill"
wait_for 30 grep -q "the learner died (signal KILL); restarting it" "$log" || fail "the learner was not restarted"
sleep 8
# Resumed from a checkpoint at most 4 s old: the lowest count the restarted learner reports may
# be up to 4 s (+ 1 s of stats lag) of updates lower, never a fresh start.
lowest=$(awk -F, -v from="$rows_before" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "learner_updates") k = i; next }
  NR - 1 > from { v = int($k); if (m == "" || v < m) m = v } END { print (m == "" ? 0 : m) }' "runs/$name/monitor.csv")
[ "$lowest" -ge $((updates_before - 5 * rate - 200)) ] ||
  fail "learner updates went back from $updates_before to $lowest after its restart (more than a checkpoint interval at $rate/s)"
echo "learner restart: $updates_before updates before the kill, $lowest the lowest after ($rate/s)"
# The policy version likewise: weights are published every few updates, so at most that share.
lowest_version=$(awk -F, -v from="$rows_before" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "policy_version") k = i; next }
  NR - 1 > from { v = int($k); if (v > 0 && (m == "" || v < m)) m = v } END { print (m == "" ? 0 : m) }' "runs/$name/monitor.csv")
allowed=$(awk -v v="$version_before" -v u="$updates_before" -v r="$rate" 'BEGIN { print int(v - (u > 0 ? v / u : 1) * (5 * r + 200) - 1) }')
[ "$lowest_version" -ge "$allowed" ] ||
  fail "the policy version went back from $version_before to $lowest_version after the learner's restart (allowed: $allowed)"
sleep 4
kill -KILL "$(pid_of evaluator)" || fail "no evaluator to kill"
wait_for 30 grep -q "the evaluator died (signal KILL); restarting it" "$log" || fail "the evaluator was not restarted"
sleep 3
kill -KILL "$(pid_of actor-0)" || fail "no actor-0 to kill"
wait_for 30 grep -q "the actor 0 died (signal KILL); restarting it" "$log" || fail "actor-0 was not restarted"
sleep 3
replay=$(pid_of replay)
kill -STOP "$replay" && sleep 5 && kill -CONT "$replay"
sleep 3
# Accounting, with the actors paused so that nothing is in transit: every step the replay server
# acknowledged was inserted, rejected, or counted as lost to its restart (its tally, which a
# thread brings up to date with the reader every 20 ms). Allowed: what a starved counter thread
# may not have seen (bounded here by the reader's chunk_backlog = 32 chunks of 16 steps), and
# below zero the chunks a killed actor (or one that gave up after the replay kill) had in flight
# that arrived nonetheless.
build/bin/apprentice-ctl --run "$name" --target actor --timeout 10 pause >/dev/null || fail "apprentice-ctl pause failed"
sleep 5
acked=$(col actor_steps_acked | cut -d. -f1) inserted=$(col replay_inserts | cut -d. -f1)
rejected=$(col replay_rejected_steps | cut -d. -f1) lost=$(col replay_lost | cut -d. -f1)
gap=$((acked - inserted - rejected - lost))
echo "accounting: acknowledged $acked, inserted $inserted, rejected $rejected, lost to the replay restart $lost: gap $gap"
[ "$acked" -gt 0 ] || fail "no acknowledged actor steps in the monitor"
[ "$gap" -le $((32 * 16)) ] && [ "$gap" -ge $((-2 * 16 * 16)) ] ||
  fail "acknowledged steps unaccounted for: $gap (acked $acked, inserted $inserted, rejected $rejected, lost $lost)"
build/bin/apprentice-ctl --run "$name" --target actor --timeout 10 resume >/dev/null || fail "apprentice-ctl resume failed"
wait "$launcher"
status=$?
[ "$status" = 0 ] || fail "the launcher exited with $status after the faults"
grep -q "^RESULT launch run=$name .*status=time budget reached" "$log" || fail "the run did not reach its budget"
demo_steps=$(build/bin/apprentice-demos info demos/inverted-pendulum-sparse2.h5 2>/dev/null | sed -n 's/.*steps[ =:]*\([0-9][0-9]*\).*/\1/p' | head -n 1)
demos_held=$(col demo_count)
[ -n "$demos_held" ] && [ "${demos_held%.*}" -gt 0 ] || fail "the monitor saw no demonstrations in the replay"
if [ -n "$demo_steps" ]; then
  [ "${demos_held%.*}" = "$demo_steps" ] || fail "the replay holds $demos_held demonstration steps, the file has $demo_steps"
fi
[ "$(col learner_updates | cut -d. -f1)" -gt 0 ] || fail "no learner updates after the restarts"
# The curves carry the demonstrations' level (their mean dense return over the file's episodes).
demo_return=$(build/bin/apprentice-demos info demos/inverted-pendulum-sparse2.h5 2>/dev/null | awk '/^mean dense return:/ { printf "%.4g", $4 }')
grep -qF "curves in runs/$name/curves.png (dashed: the demonstrations' return $demo_return" "$log" ||
  fail "the curves do not show the demonstrations' return $demo_return"
sleep 1
stray=$(pgrep -f -- "run.name=$name|--run $name( |\$)" || true)
[ -z "$stray" ] || fail "processes left behind: $(ps -o pid,args -p $stray | tail -n +2)"

# SIGKILL of the launcher: the children notice (parent-death signal) and stop cleanly.
name2=$name-2
scripts/launch_cluster.sh --no-setup --config configs/inverted-pendulum-sparse2-ddpgfd.yaml --name "$name2" --cores 1 --set budget.wall_s=120 "${overrides[@]}" >"$log" 2>&1 &
launcher=$!
wait_for 60 test -s "runs/$name2/monitor.csv" || fail "the second run did not start"
kill -KILL "$launcher"
# (the pattern's [.] keeps pgrep from matching the bash -c that runs it)
wait_for 15 bash -c "! pgrep -f -- 'run[.]name=$name2|--run[ ]$name2' >/dev/null" ||
  fail "children of a killed launcher still run after 15 s: $(pgrep -af -- "run.name=$name2")"
echo "PASS: replay, learner and evaluator killed, replay stopped, launcher killed: run finished, demos held once, no orphans"
