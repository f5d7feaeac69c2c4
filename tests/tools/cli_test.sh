#!/usr/bin/env bash
# Every binary's command-line contract (core/runtime/process_main.h): --help and --version exit 0,
# --version prints "NAME X.Y.Z (git abcdef0[, dirty])"; an unknown option (in a subcommand too),
# a missing subcommand or required argument, a config file that does not exist and --resume from
# a missing or damaged checkpoint exit 2; a runtime failure exits 1. The four tools and the four process binaries; and apprentice-ctl
# provenance writes valid JSON with the resolved config.
#   cli_test.sh BIN_DIR SOURCE_DIR
set -uo pipefail
bin=$1 src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$src"
out=$tmp/out
source "$src/tests/common/expect.sh"
run=cli-tools-$$
touch "$tmp/file"  # a regular file: "$tmp/file/x" can never be created (even by root)
version=$(sed -nE 's/^project\(apprentice VERSION ([0-9.]+).*/\1/p' CMakeLists.txt)
[ -n "$version" ] || { echo "FAIL: no project(apprentice VERSION ...) in CMakeLists.txt"; exit 1; }

tools="apprentice-ctl apprentice-monitor apprentice-render apprentice-demos"
processes="apprentice-actor apprentice-replay-server apprentice-learner apprentice-discriminator"
for b in $tools $processes; do
  expect 0 "$b --help" "$bin/$b" --help
  grep -q -- "--version" "$tmp/out" || fail "$b --help does not list --version"
  expect 0 "$b --version" "$bin/$b" --version
  line=$(head -n 1 "$tmp/out")
  [[ "$line" =~ ^$b\ ([0-9.]+)\ \(git\ ([0-9a-f]{7}|unknown)(,\ dirty)?\)$ ]] || fail "$b --version printed '$line'"
  [ "${BASH_REMATCH[1]:-}" = "$version" ] || fail "$b --version says ${BASH_REMATCH[1]:-?}, CMakeLists.txt $version"
  commit=${BASH_REMATCH[2]:-unknown}
  if [ "$commit" != unknown ] && git rev-parse --git-dir >/dev/null 2>&1; then
    git cat-file -e "$commit^{commit}" 2>/dev/null || fail "$b --version names commit $commit, not one of this repository"
  fi
  [ "$(wc -l <"$tmp/out")" = 1 ] || fail "$b --version printed more than one line"
  expect 2 "$b with an unknown option" "$bin/$b" --no-such-option
done

# Tools: subcommands, required arguments, missing files, runtime failures.
ctl=$bin/apprentice-ctl
expect 2 "ctl without a subcommand" "$ctl" --run "$run"
expect 2 "ctl with an unknown subcommand" "$ctl" frobnicate
expect 2 "ctl with an unknown option in a subcommand" "$ctl" stop --no-such-option
expect 2 "ctl snapshot without --out" "$ctl" --run "$run" snapshot
expect 2 "ctl provenance without --config" "$ctl" provenance --out "$tmp/p.json"
expect 2 "ctl provenance with a missing config file" "$ctl" provenance --config /nonexistent.yaml --out "$tmp/p.json"
grep -q "/nonexistent.yaml" "$tmp/out" || fail "ctl provenance does not name the missing config file"
expect 2 "ctl provenance with a malformed override" "$ctl" provenance --config configs/default.yaml --set nonsense --out "$tmp/p.json"
expect 0 "ctl stop --help" "$ctl" stop --help
expect 0 "ctl --version after a subcommand" "$ctl" stop --version
expect 1 "ctl stop with no process listening" "$ctl" --run "$run" stop --timeout 0.3
expect 1 "ctl stop with no process listening, main options after the subcommand" "$ctl" stop --run "$run" --timeout 0.3
grep -q "no process of run '$run' is listening" "$tmp/out" || fail "ctl does not say that nobody listens"
expect 1 "ctl snapshot with no weights published" "$ctl" --run "$run" snapshot --out "$tmp/s.snap" --timeout 0.3
expect 1 "ctl provenance into an unwritable path" "$ctl" provenance --config configs/default.yaml --out "$tmp/file/p.json"

monitor=$bin/apprentice-monitor
expect 2 "monitor plot without --csv" "$monitor" plot --out "$tmp/c.png"
expect 2 "monitor with an unknown option in plot" "$monitor" plot --csv x.csv --no-such-option
expect 2 "monitor plot of a missing CSV" "$monitor" plot --csv /nonexistent.csv --out "$tmp/c.png"
expect 2 "monitor with a bad --period" "$monitor" --period 0
printf 'wall_s,env_steps,eval_return\n0,0,1\n1,100,2\n' >"$tmp/m.csv"
expect 0 "monitor plot" "$monitor" plot --csv "$tmp/m.csv" --out "$tmp/c.png"
expect 1 "monitor plot into an unwritable path" "$monitor" plot --csv "$tmp/m.csv" --out "$tmp/file/c.png"

render=$bin/apprentice-render
expect 2 "render without a task" "$render" --out "$tmp/v.avi"
expect 2 "render with --episodes missing its value" "$render" --config configs/default.yaml --episodes
expect 2 "render with a missing config file" "$render" --config /nonexistent.yaml --out "$tmp/v.avi"
grep -q "/nonexistent.yaml" "$tmp/out" || fail "render does not name the missing config file"
expect 2 "render with a missing policy file" "$render" --config configs/default.yaml --policy /nonexistent.snap --out "$tmp/v.avi"
expect 1 "render into an unwritable path" "$render" --config configs/default.yaml --out "$tmp/file/v.avi"

demos=$bin/apprentice-demos
expect 2 "demos without a subcommand" "$demos"
expect 2 "demos with an unknown option in a subcommand" "$demos" info --no-such-option demos/reacher-sparse1.h5
expect 2 "demos info without a file" "$demos" info
expect 2 "demos merge without --out" "$demos" merge demos/reacher-sparse1.h5
expect 2 "demos script with a missing config file" "$demos" script --config /nonexistent.yaml --episodes 1 --out "$tmp/d.h5"
grep -q "/nonexistent.yaml" "$tmp/out" || fail "demos does not name the missing config file"
expect 1 "demos merge into an unwritable path" "$demos" merge demos/reacher-sparse1.h5 --out "$tmp/file/d.h5"

# SIGINT/SIGTERM (the shared handlers) end a recording without writing it and a video early, exit 1.
interrupt() {  # signal wait-for-pattern description command...   (output in $tmp/out)
  local sig=$1 pattern=$2 what=$3; shift 3
  "$@" >"$tmp/out" 2>&1 &
  local pid=$!
  for _ in $(seq 300); do grep -q "$pattern" "$tmp/out" && break; sleep 0.1; done
  kill "-$sig" "$pid"
  wait "$pid"
  local got=$?
  [ "$got" = 1 ] || fail "$what: exit $got after SIG$sig, expected 1"
  grep -q "interrupted (signal" "$tmp/out" || fail "$what: no 'interrupted' message"
}
interrupt INT "^episode 1/" "demos script" "$demos" script --task reacher-sparse1 --episodes 100000 --out "$tmp/i.h5"
[ ! -e "$tmp/i.h5" ] || fail "an interrupted recording wrote $tmp/i.h5"
interrupt TERM "^episode 0:" "render" "$render" --config configs/default.yaml --episodes 100000 --out "$tmp/i.avi"
[ -s "$tmp/i.avi" ] || fail "an interrupted render left no video"

# Process binaries (tests/cluster/process_cli_test.sh has the rest of their contract).
for b in $processes; do
  expect 2 "$b with --config missing its value" "$bin/$b" --config
  expect 2 "$b with a missing config file" "$bin/$b" --config /nonexistent.yaml
  grep -q "/nonexistent.yaml" "$tmp/out" || fail "$b does not name the missing config file"
done
expect 2 "the learner without --config" "$bin/apprentice-learner" --run "$run"
expect 2 "the replay server without a config" "$bin/apprentice-replay-server" --run "$run"
expect 1 "an actor whose run config never comes" "$bin/apprentice-actor" --run "$run" --config-timeout 0.5
expect 1 "a discriminator whose run config never comes" "$bin/apprentice-discriminator" --run "$run" --config-wait 0.5
printf 'not a checkpoint' >"$tmp/bad.ckpt"
# --resume never starts from scratch silently: a damaged or a missing checkpoint is exit 2, named.
for role in replay learner; do
  b=apprentice-replay-server; [ "$role" = learner ] && b=apprentice-learner
  expect 2 "the $role resuming from a damaged checkpoint" "$bin/$b" \
    --config configs/default.yaml --set "run.name=$run" --set "$role.checkpoint.path=$tmp/bad.ckpt" --resume
  grep -q "$tmp/bad.ckpt" "$tmp/out" || fail "the $role does not name the damaged checkpoint"
  expect 2 "the $role resuming from a missing checkpoint" "$bin/$b" \
    --config configs/default.yaml --set "run.name=$run" --set "$role.checkpoint.path=$tmp/none.ckpt" --resume
  grep -q "allow-fresh" "$tmp/out" || fail "the $role does not point to --allow-fresh"
done

# provenance: valid JSON, the overrides applied, the command line kept byte for byte.
command="scripts/launch_cluster.sh --set 'run.note=\"quoted\" \\ back'	--name λ"
expect 0 "ctl provenance" "$ctl" provenance --config configs/default.yaml --set learner.batch_size=64 \
  --set "run.name=$run" --command "$command" --out "$tmp/p.json"
python3 - "$tmp/p.json" "$run" "$command" "$version" >"$tmp/out" 2>&1 <<'PY' || fail "provenance.json"
import json, sys
path, run, command, version = sys.argv[1:]
p = json.load(open(path, encoding="utf-8"))
assert p["command"] == command, p["command"]
assert p["config"]["run"]["name"] == run, p["config"]["run"]
assert p["config"]["learner"]["batch_size"] == 64, p["config"]["learner"]
assert p["overrides"] == ["learner.batch_size=64", "run.name=" + run], p["overrides"]
assert p["project"]["version"] == version, p["project"]
for key in ("git_commit", "git_dirty"):
    assert key in p["project"], key
for key in ("hostname", "cpu_model", "cores"):
    assert key in p["host"], key
for key in ("mujoco", "cyclonedds", "eigen", "opencv", "hdf5", "yaml-cpp"):
    assert key in p["libraries"], key
assert p["blas"]["library"] != "unknown", p["blas"]
PY

[ "$failures" = 0 ] || { echo "$failures check(s) failed"; exit 1; }
echo "PASS: tool and process command lines"
