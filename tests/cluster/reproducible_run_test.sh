#!/usr/bin/env bash
# Same seed, same machine, one actor: the same run. An on-policy learner with one actor in
# lockstep (actor.lockstep_steps = learner.batch_steps, max_policy_lag 0) is run three times over
# DDS, twice with run.seed 1 and once with run.seed 2. The learner's final checkpoint (policy,
# value net, optimiser state, normaliser, counters: the end of the learning curve and everything
# that produced it) must be byte-identical for the same seed and differ for the other seed.
#   reproducible_run_test.sh BIN_DIR
set -uo pipefail
bin=$1
work=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; done; rm -rf "$work"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; for f in "$work"/*.log; do echo "--- $f"; tail -n 12 "$f"; done; exit 1; }

run() {  # tag seed
  local tag=$1 seed=$2 name=repro-$$-$1
  cat >"$work/$tag.yaml" <<YAML
run: {name: $name, seed: $seed, dir: $work/$tag}
task: {name: inverted-pendulum}
algorithm: ppo
policy: {hidden: [16, 16]}
actor: {envs: 2, chunk_length: 32, lockstep_steps: 512, stats_period_s: 0.5}
learner:
  batch_steps: 512
  max_policy_lag: 0
  max_iterations: 4
  checkpoint: {every_s: 0}
  ppo: {epochs: 2, minibatch: 128}
  value: {hidden: [16, 16], epochs: 2, minibatch: 128}
YAML
  "$bin/apprentice-learner" --config "$work/$tag.yaml" --id learner >"$work/$tag-learner.log" 2>&1 &
  local learner=$!
  pids+=("$learner")
  "$bin/apprentice-actor" --config "$work/$tag.yaml" --id actor-0 >"$work/$tag-actor.log" 2>&1 &
  local actor=$!
  pids+=("$actor")
  local waited=0
  while kill -0 "$learner" 2>/dev/null; do
    sleep 0.2
    waited=$((waited + 1))
    [ "$waited" -lt 600 ] || fail "run $tag: the learner did not finish 4 iterations in 120 s"
  done
  wait "$learner" || fail "run $tag: the learner exited with $?"
  kill -TERM "$actor" 2>/dev/null
  wait "$actor" 2>/dev/null
  [ -s "$work/$tag/checkpoints/learner.ckpt" ] || fail "run $tag wrote no learner checkpoint"
}

run a 1
run b 1
run c 2
cmp -s "$work/a/checkpoints/learner.ckpt" "$work/b/checkpoints/learner.ckpt" ||
  fail "two runs with run.seed 1 ended in different learner states"
cmp -s "$work/a/checkpoints/learner.ckpt" "$work/c/checkpoints/learner.ckpt" &&
  fail "runs with run.seed 1 and 2 ended in the same learner state: the seed changes nothing"
grep -q "4 iterations" "$work/a-learner.log" || fail "the learner did not report 4 iterations"
echo "PASS: same seed, same learner state after 4 lockstep iterations; another seed differs"
