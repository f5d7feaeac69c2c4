#!/usr/bin/env bash
# The reproduction harness (scripts/reproduce.sh) on a tiny protocol: PPO on sparse
# InvertedDoublePendulum, one seed. A run interrupted by SIGTERM resumes from its checkpoints on
# the next call and finishes its budget; its CSV holds the evaluator's rounds at the fixed
# cadence (the first at 0 env steps, then at or after each multiple of E, none past the budget)
# and its wall clock goes on across the resume; the report is generated from the CSVs (table
# row, curves PNG); a supervised imitator (BC) runs to its iteration budget without env steps,
# every published policy scored, and is reported as a level; a CSV of another method whose name
# starts with this one's is not taken for one of its seeds; a finished protocol runs nothing
# again; a bad protocol names its file, line and field.
#   reproduce_test.sh SOURCE_DIR
set -uo pipefail
cd "$1"
study=reproduce-test-$$
out=$(mktemp -d)
log=$(mktemp)
name=$study-inverted-double-pendulum-sparse4-ppo-s1
bc_name=$study-inverted-double-pendulum-sparse4-bc-s1
cleanup() {
  pkill -KILL -f -- "run.name=$name" 2>/dev/null; pkill -KILL -f -- "run.name=$bc_name" 2>/dev/null
  rm -rf "$out" "$log" "runs/$name" "runs/$name.launch.log" "runs/$bc_name" "runs/$bc_name.launch.log"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; cat "$log"; tail -n 20 "runs/$name.launch.log" 2>/dev/null; exit 1; }
budget=150000 every=20000
printf 'task\tmethod\tconfig\tsteps\teval_every\teval_episodes\tseeds\tdemos\tdemo_episodes\tsets\n' >"$out/protocol.tsv"
printf 'inverted-double-pendulum-sparse4\tppo\tconfigs/inverted-double-pendulum-sparse4-ppo.yaml\t%s\t%s\t2\t1\tdemos/inverted-double-pendulum-sparse4.h5\t1\tactor.envs=4\n' \
  "$budget" "$every" >>"$out/protocol.tsv"
printf 'task\tdemonstration\texpert\tpaper\tpaper_std\tsource\ninverted-double-pendulum-sparse4\t520.23\t8399.86\t9116.08\t1290.74\tKang et al. 2018\n' >"$out/reference.tsv"

# Interrupt the first run once it has trained a little: it checkpoints and stops.
scripts/reproduce.sh "$study" --out "$out" --launcher-arg=--cores --launcher-arg=1 >"$log" 2>&1 &
harness=$!
for _ in $(seq 120); do
  sleep 0.5
  n=$(grep -c "evaluation of policy" "runs/$name/logs/evaluator.log" 2>/dev/null || true)
  [ "${n:-0}" -ge 2 ] && break
done
kill -TERM "$harness"
wait "$harness"
code=$?
[ "$code" = 130 ] || fail "an interrupted harness exited $code, not 130"
[ ! -e "$out/inverted-double-pendulum-sparse4/ppo-s1.csv" ] || fail "an interrupted run left a result file"
[ -s "runs/$name/checkpoints/learner.ckpt" ] || fail "the interrupted run left no learner checkpoint"

# The next call resumes it and finishes.
scripts/reproduce.sh "$study" --out "$out" --launcher-arg=--cores --launcher-arg=1 >"$log" 2>&1 || fail "the resumed harness failed"
grep -q "resuming $name" "$log" || fail "the second call did not resume the interrupted run"
csv=$out/inverted-double-pendulum-sparse4/ppo-s1.csv
[ -s "$csv" ] || fail "no $csv"
python3 - "$csv" "$budget" "$every" <<'PY' >>"$log" 2>&1 || fail "the result CSV breaks the protocol (see above)"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
budget, every = int(sys.argv[2]), int(sys.argv[3])
steps = [int(r["env_steps"]) for r in rows]
assert steps[0] == 0, f"the first evaluation is at {steps[0]} env steps, not 0"
assert all(s <= budget for s in steps), f"an evaluation past the budget: {steps}"
assert steps == sorted(steps) and len(set(s // every for s in steps)) == len(steps), \
    f"not one evaluation per cadence interval: {steps}"
assert len(steps) >= 5, f"only {len(steps)} evaluations in {budget} env steps at every {every}"
walls = [float(r["wall_s"]) for r in rows]
assert walls == sorted(walls), f"the wall clock goes back across the resume: {walls}"
print(f"evaluations at {steps}, wall clock {walls}")
PY
grep -q "^| ppo | 1 of 1 | 150,000 | " "$out/README.md" || fail "the report has no ppo row: $(cat "$out/README.md")"
[ -s "$out/inverted-double-pendulum-sparse4.png" ] || fail "no curves PNG"

# An imitator row: no env steps, its own iteration budget, every published policy evaluated.
printf 'inverted-double-pendulum-sparse4\tbc\tconfigs/inverted-double-pendulum-sparse4-bc.yaml\t%s\t%s\t2\t1\tdemos/inverted-double-pendulum-sparse4.h5\t1\tlearner.max_iterations=400\n' \
  "$budget" "$every" >>"$out/protocol.tsv"
scripts/reproduce.sh "$study" --out "$out" >"$log" 2>&1 || fail "the imitator run failed"
bc_csv=$out/inverted-double-pendulum-sparse4/bc-s1.csv
[ -s "$bc_csv" ] || fail "no $bc_csv"
python3 - "$bc_csv" <<'PY' >>"$log" 2>&1 || fail "the imitator's CSV is wrong (see above)"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) >= 2, f"only {len(rows)} evaluations of the imitator"
assert all(int(r["env_steps"]) == 0 for r in rows), "an imitator with env steps"
versions = [int(r["policy_version"]) for r in rows]
assert versions == sorted(versions) and len(set(versions)) == len(versions), versions
PY
grep -q "^| bc | 1 of 1 | none (imitator) | " "$out/README.md" || fail "the report has no imitator row: $(cat "$out/README.md")"

# Another method whose name starts with this one's (ddpg, ddpg-shaped) is not counted as its seed.
cp "$csv" "$out/inverted-double-pendulum-sparse4/ppo-shaped-s1.csv"
# Done runs are not run again; the report regenerates from the CSVs alone.
scripts/reproduce.sh "$study" --out "$out" >"$log" 2>&1 || fail "a finished protocol failed"
grep -q "2 done, 0 to run" "$log" || fail "a finished protocol ran again"
grep -q "^| ppo | 1 of 1 | " "$out/README.md" || fail "another method's CSV counted as a ppo seed: $(grep '^| ppo' "$out/README.md")"

# A bad protocol: file, line and field named, exit 2.
printf 'inverted-double-pendulum-sparse4\tppo\tconfigs/inverted-double-pendulum-sparse4-ppo.yaml\tmany\t1\t1\t1\t-\t0\t-\n' >>"$out/protocol.tsv"
scripts/reproduce.sh "$study" --out "$out" >"$log" 2>&1
code=$?
[ "$code" = 2 ] || fail "a bad protocol exited $code, not 2"
grep -q "protocol.tsv: line 4, field 'steps'" "$log" || fail "the error does not name the line and field"
echo "PASS"
