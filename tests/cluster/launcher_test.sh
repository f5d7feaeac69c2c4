#!/usr/bin/env bash
# The launcher refuses a bad config or hosts file before starting anything; it takes its budget from --set; it
# starts a small cluster, restarts a killed actor, stops on its time budget with a clean shutdown
# (exit 0, a RESULT line, monitor rows, provenance.json, curves.png), learned (the best evaluation
# return is far above the initial policy's) and leaves no stray processes. Its recorder
# (runs/NAME/stats.csv) keeps every stats field, extras included, and shows the processes that a
# pause stopped still publishing, marked paused.
#   launcher_test.sh SOURCE_DIR
set -uo pipefail
cd "$1"
name=launcher-test-$$
log=$(mktemp)
cfg=$(mktemp --suffix=.yaml)
cleanup() { pkill -KILL -f -- "run.name=$name" 2>/dev/null; rm -rf "runs/$name" "$log" "$cfg"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; cat "$log"; for f in runs/"$name"/logs/*.log; do echo "--- $f"; tail -n 15 "$f"; done; exit 1; }
cat >"$cfg" <<YAML
run: {name: $name, seed: 2}
task: {name: inverted-pendulum}
algorithm: ddpg
policy: {hidden: [32, 32]}
actor: {envs: 2, chunk_length: 16, stats_period_s: 0.5}
evaluator: {episodes: 2}
replay:
  tables:
    prioritized: {enabled: false}
    uniform: {enabled: true, capacity: 20000, min_size_to_sample: 200, max_chunk_steps: 16}
learner: {batch_size: 32, publish_every: 20, critic: {hidden: [32, 32]}}
YAML
# A config the learner rejects stops the launch before anything starts, with the field named.
scripts/launch_cluster.sh --no-setup --config "$cfg" --set learner.shaping.lambda1=-1 --seconds 5 >"$log" 2>&1
status=$?
[ "$status" = 2 ] || fail "a negative lambda1 gave exit $status, not 2"
grep -q "lambda1" "$log" || fail "the error does not name learner.shaping.lambda1"
[ ! -e "runs/$name/logs/replay.log" ] || fail "a process started despite the bad config"
rm -rf "runs/$name"
# So does a hosts file (--hosts) with a line whose actor counts are not positive integers.
printf '# host actors-per-core cores [dir]\n127.0.0.1 two 1\n' >"$cfg.hosts"
scripts/launch_cluster.sh --no-setup --config "$cfg" --hosts "$cfg.hosts" --insecure --seconds 5 >"$log" 2>&1
status=$?
rm -f "$cfg.hosts"
[ "$status" = 2 ] || fail "a bad hosts line gave exit $status, not 2"
grep -q "'127.0.0.1' needs ACTORS_PER_CORE and CORES" "$log" || fail "the error does not name the bad host line"
[ ! -e "runs/$name/logs/replay.log" ] || fail "a process started despite the bad hosts file"
rm -rf "runs/$name"
# The budget comes through --set, read with the same config code as every other key.
scripts/launch_cluster.sh --no-setup --config "$cfg" --cores 1 --actors-per-core 2 --set budget.wall_s=90 >"$log" 2>&1 &
launcher=$!
# Kill one actor once the cluster runs; the launcher must start it again.
for _ in $(seq 60); do
  sleep 1
  victim=$(pgrep -f -- "run.name=$name.*--id actor-1" | head -n1)
  [ -n "$victim" ] && [ -s "runs/$name/monitor.csv" ] && break
done
[ -n "${victim:-}" ] || fail "actor-1 never started"
sleep 5
kill -KILL "$victim"
# Pause the whole run for a while: paused processes go on publishing stats, marked paused.
sleep 5
build/bin/apprentice-ctl --run "$name" --timeout 10 pause >>"$log" 2>&1 || fail "apprentice-ctl pause failed"
sleep 4
build/bin/apprentice-ctl --run "$name" --timeout 10 resume >>"$log" 2>&1 || fail "apprentice-ctl resume failed"
wait "$launcher"
status=$?
[ "$status" = 0 ] || fail "launcher exited with $status"
grep -q "the actor 1 died (signal KILL); restarting it" "$log" || fail "the killed actor was not restarted with its cause"
grep -q "^RESULT launch run=$name" "$log" || fail "no RESULT line"
grep -q "time budget reached" "$log" || fail "the run did not stop on budget.wall_s given with --set"
# The launch recorded what it ran (apprentice-ctl provenance): valid JSON, the resolved config.
python3 - "runs/$name/provenance.json" "$name" <<'PY' >>"$log" 2>&1 || fail "runs/$name/provenance.json is missing or wrong"
import json, sys
p = json.load(open(sys.argv[1], encoding="utf-8"))
assert p["config"]["run"]["name"] == sys.argv[2] and p["config"]["learner"]["batch_size"] == 32, p["config"]
assert "--actors-per-core 2 --set budget.wall_s=90" in p["command"], p["command"]
assert p["project"]["version"] and p["project"]["git_commit"] and p["host"]["cores"] >= 1, p
PY
[ -s "runs/$name/curves.png" ] || fail "the launcher drew no runs/$name/curves.png"
[ -s "runs/$name/final.mp4" ] || fail "the launcher left no video of the final policy (runs/$name/final.mp4)"
# The recorder kept every field: the learner's extras (its reject count, its paused flag), the
# replay server's per-reason rejects, each actor's own rows, and rows marked paused from the
# learner and from the actors while the run was paused.
python3 - "runs/$name/stats.csv" <<'PY' >>"$log" 2>&1 || fail "runs/$name/stats.csv lacks fields (see above)"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1], encoding="utf-8")))
assert rows and list(rows[0]) == ["wall_s", "env_steps", "topic", "sender", "incarnation", "seq", "field", "value"], list(rows[0])
have = {(r["topic"], r["field"]) for r in rows}
for need in [("learner", "critic_loss"), ("learner", "rejects"), ("learner", "paused"), ("actor", "paused"),
             ("actor", "steps_published"), ("replay", "total_inserts"), ("episode", "dense_return")]:
    assert need in have, f"no {need} in the record"
assert any(f.startswith("rejects.") for t, f in have if t == "replay"), "no per-reason replay rejects"
paused = {(r["topic"], r["sender"]) for r in rows if r["field"] == "paused" and float(r["value"]) == 1}
assert any(t == "learner" for t, _ in paused), f"no learner stats marked paused: {paused}"
assert sum(t == "actor" for t, _ in paused) >= 2, f"fewer than 2 actors published stats marked paused: {paused}"
senders = {r["sender"] for r in rows if r["topic"] == "actor"}
assert {"actor-0", "actor-1"} <= senders, senders
print(f"stats.csv: {len(rows)} lines, {len(have)} (topic, field) pairs, paused senders {sorted(paused)}")
PY
rows=$(($(wc -l <"runs/$name/monitor.csv") - 1))
[ "$rows" -ge 5 ] || fail "the monitor wrote $rows rows"
# Something was learned: the best evaluation return is far above what the initial policy gets
# (2 to 10 steps up on inverted-pendulum; learner_cluster_dense_test). The first one the monitor
# recorded is printed too (an early policy's, not always the initial one's). Measured on a
# loaded 2-core machine (2 runs): first 142.4 and 124.9, best 1000 both (the most an episode
# gives).
read -r first_eval best_eval < <(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "eval_return") r = i; if ($i == "eval_episodes") e = i } next }
  $e > 0 { if (f == "") f = $r; if (b == "" || $r > b) b = $r } END { print (f == "" ? "nan" : f), (b == "" ? "nan" : b) }' "runs/$name/monitor.csv")
echo "eval_return: first $first_eval, best $best_eval"
awk -v f="$first_eval" -v b="$best_eval" 'BEGIN { exit !(b != "nan" && b >= 300) }' ||
  fail "nothing learned: the best evaluation return is $best_eval (first $first_eval), not 300 or more"
sleep 1
stray=$(pgrep -f -- "run.name=$name" | grep -v "^$$\$" || true)
[ -z "$stray" ] || fail "stray processes after the launcher exited: $(ps -o pid,args -p $stray | tail -n +2)"
[ -f "runs/$name/checkpoints/replay.ckpt" ] || echo "note: no replay checkpoint was written"
echo "PASS: $(grep '^RESULT' "$log")"
