#!/usr/bin/env bash
# Replay shards learn like one replay server. The DDPGfD inverted-pendulum sparse job
# (configs/inverted-pendulum-sparse2-ddpgfd.yaml, two actors) runs with --replay-shards 1 and
# with --replay-shards 2; each must reach the same evaluation target (best eval_return >= 300,
# the initial policy gets ~10) within its budget. With two shards: both servers inserted steps
# (actor i feeds shard i mod 2) and served batches; the rows the learner took from each shard
# match its priority mass (the learner's shard<k>.rows against Σ B·m_k/M, shard<k>.expected_rows,
# within 0.05 of all rows); priority updates reached both and every key the learner sent back
# was applied by the shard that owns it; the monitor's replay_inserts is the sum over the shards;
# and the run-wide rate limiter gave the two equally fast actors about equal shares of the
# inserts (each shard at least 30 %), although shard 0, with the demonstrations' mass, serves
# most of the samples (limited each on its own, shard 1 had got 10 % in one run).
#   sharding_test.sh SOURCE_DIR
set -uo pipefail
cd "$1"
name=sharding-test-$$
log=$(mktemp)
cleanup() { pkill -KILL -f -- "run.name=$name" 2>/dev/null; rm -rf "runs/$name-1" "runs/$name-2" "$log"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; tail -n 30 "$log"; for f in runs/"$run"/logs/*.log; do echo "--- $f"; tail -n 8 "$f"; done; exit 1; }
target=300
overrides=(--set learner.pretrain.steps=300 --set replay.tables.prioritized.min_size_to_sample=200
           --set budget.target.metric=eval_return --set budget.target.value=$target --set budget.target.rounds=1)
best_eval() { awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "eval_return") r = i; if ($i == "eval_episodes") e = i } next }
  $e > 0 && (b == "" || $r > b) { b = $r } END { print (b == "" ? "nan" : b) }' "runs/$1/monitor.csv"; }
# last value of a stats field of one sender: stats.csv is wall_s,env_steps,topic,sender,incarnation,seq,field,value
stat() { awk -F, -v s="$1" -v f="$2" '$4 == s && $7 == f { v = $8 } END { print (v == "" ? 0 : v) }' "runs/$run/stats.csv"; }

for shards in 1 2; do
  run=$name-$shards
  start=$SECONDS
  scripts/launch_cluster.sh --no-setup --quiet --no-video --config configs/inverted-pendulum-sparse2-ddpgfd.yaml \
    --name "$run" --cores 1 --actors-per-core 2 --replay-shards "$shards" --set budget.wall_s=80 "${overrides[@]}" >"$log" 2>&1
  status=$?
  [ "$status" = 0 ] || fail "$shards shard(s): the launcher exited with $status"
  best=$(best_eval "$run")
  echo "$shards shard(s): best eval_return $best in $((SECONDS - start)) s; $(grep '^RESULT' "$log")"
  awk -v b="$best" -v t="$target" 'BEGIN { exit !(b != "nan" && b >= t) }' ||
    fail "$shards shard(s): the best evaluation return is $best, not $target or more"
done

# run is the two-shard run here.
[ -s "runs/$run/logs/replay-0.log" ] && [ -s "runs/$run/logs/replay-1.log" ] || fail "not two replay server logs"
grep -q "shard 0 of 2" "runs/$run/logs/replay-0.log" || fail "replay-0 does not own shard 0"
grep -q "shard 1 of 2" "runs/$run/logs/replay-1.log" || fail "replay-1 does not own shard 1"
[ -s "runs/$run/checkpoints/replay-0.ckpt" ] && [ -s "runs/$run/checkpoints/replay-1.ckpt" ] || fail "not a checkpoint per shard"
total_inserts=0
for k in 0 1; do
  inserts=$(stat "replay-$k" total_inserts) samples=$(stat "replay-$k" prioritized.samples)
  applied=$(stat "replay-$k" prioritized.priority_updates) invalid=$(stat "replay-$k" prioritized.invalid_priority_updates)
  demos=$(stat "replay-$k" demo_count)
  rows=$(stat learner "shard$k.rows") expected=$(stat learner "shard$k.expected_rows") sent=$(stat learner "shard$k.priority_keys")
  echo "shard $k: inserts $inserts, demos $demos, samples served $samples, rows taken $rows (expected $expected), priority keys sent $sent, applied $applied, invalid $invalid"
  awk -v v="$inserts" 'BEGIN { exit !(v > 0) }' || fail "shard $k inserted nothing"
  awk -v v="$samples" 'BEGIN { exit !(v > 0) }' || fail "shard $k served no samples"
  awk -v v="$applied" 'BEGIN { exit !(v > 0) }' || fail "no priority update reached shard $k"
  awk -v v="$invalid" 'BEGIN { exit !(v == 0) }' || fail "shard $k got $invalid priority updates for keys it does not own"
  eval "rows_$k=$rows expected_$k=$expected"
  total_inserts=$(awk -v a="$total_inserts" -v b="$inserts" 'BEGIN { print a + b }')
done
# Equal shares: each shard at least 30 % of the inserts.
awk -v a="$(stat replay-0 total_inserts)" -v b="$(stat replay-1 total_inserts)" 'BEGIN { t = a + b
  exit !(t > 0 && a >= 0.3 * t && b >= 0.3 * t) }' ||
  fail "the shards' inserts ($(stat replay-0 total_inserts), $(stat replay-1 total_inserts)) are not about equal"
echo "run-wide limiter: shard 0 held its inserts back for $(stat replay-0 limiter.defer_s) s, shard 1 for $(stat replay-1 limiter.defer_s) s"
[ "$(stat replay-0 demo_count)" != 0 ] && [ "$(stat replay-1 demo_count)" = 0 ] || fail "the demonstrations are not in shard 0 alone"
# Rows taken in proportion to mass: |rows_k - expected_k| within 0.05 of all rows.
awk -v r0="$rows_0" -v r1="$rows_1" -v e0="$expected_0" -v e1="$expected_1" 'BEGIN { t = r0 + r1; d = r1 - e1; if (d < 0) d = -d
  exit !(t > 0 && r0 > 0 && r1 > 0 && d <= 0.05 * t) }' || fail "rows from the shards ($rows_0, $rows_1) do not follow their masses ($expected_0, $expected_1)"
# The monitor's replay_inserts sums the shards (the last row may lag the last stats by a second).
monitor_inserts=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "replay_inserts") k = i; next } { v = $k } END { print v }' "runs/$run/monitor.csv")
awk -v m="$monitor_inserts" -v t="$total_inserts" 'BEGIN { exit !(m > 0.9 * t && m <= t) }' ||
  fail "monitor replay_inserts $monitor_inserts is not the shards' sum $total_inserts"
echo "PASS: both runs reached eval_return >= $target; two shards filled, sampled by mass and updated"
