#!/usr/bin/env bash
# Drives the apprentice-demos binary as a user would: help and usage errors with their exit
# codes, info on every shipped file, script and merge, and `record` from the shipped Hopper
# expert snapshot reproducing the shipped hopper-sparse3 demonstrations episode for episode.
#   demos_cli_test.sh BIN_DIR SOURCE_DIR
set -uo pipefail
bin=$1/apprentice-demos
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
expect_rc() {  # rc command...   (output in $tmp/out)
  local want=$1; shift
  "$@" >"$tmp/out" 2>&1; local rc=$?
  [ "$rc" = "$want" ] || { cat "$tmp/out"; fail "'$*' exited $rc, expected $want"; }
}
cd "$src"

expect_rc 0 "$bin" --help
grep -q record "$tmp/out" && grep -q script "$tmp/out" && grep -q merge "$tmp/out" || fail "--help lists no subcommands"
expect_rc 2 "$bin"                                  # no subcommand
expect_rc 2 "$bin" frobnicate
expect_rc 2 "$bin" script --task no-such-task --episodes 1 --out "$tmp/x.h5"
grep -q "no-such-task" "$tmp/out" || fail "unknown task not named"
printf 'not hdf5' >"$tmp/bad.h5"
expect_rc 2 "$bin" info "$tmp/bad.h5"
grep -q "$tmp/bad.h5" "$tmp/out" || fail "bad file not named"

# Every shipped file is readable and says what it holds.
for f in demos/*.h5; do
  expect_rc 0 "$bin" info "$f"
  task=$(basename "$f" .h5)
  grep -qE "^task: +$task\$" "$tmp/out" || { cat "$tmp/out"; fail "$f: task attribute is not $task"; }
  grep -qE '^episodes: +[1-9]' "$tmp/out" || fail "$f: no episodes"
done

# script writes a file that info reads back with the requested episode count; merge adds them.
expect_rc 0 "$bin" script --task reacher-sparse1 --episodes 2 --noise 0.1 --seed 3 --out "$tmp/a.h5"
expect_rc 0 "$bin" info "$tmp/a.h5"
grep -qE '^episodes: +2$' "$tmp/out" || { cat "$tmp/out"; fail "script wrote the wrong episode count"; }
expect_rc 0 "$bin" merge "$tmp/a.h5" demos/reacher-sparse1.h5 --out "$tmp/m.h5"
expect_rc 0 "$bin" info "$tmp/m.h5"
grep -qE '^episodes: +7$' "$tmp/out" || { cat "$tmp/out"; fail "merge of 2 + 5 episodes"; }
expect_rc 2 "$bin" merge "$tmp/a.h5" demos/hopper-sparse3.h5 --out "$tmp/bad-merge.h5"
grep -q "hopper-sparse3.h5" "$tmp/out" || { cat "$tmp/out"; fail "dimension mismatch does not name the file"; }

# Recording from the shipped expert reproduces the shipped file (same seed, same noise).
expect_rc 0 "$bin" info demos/hopper-sparse3.h5
awk '/^ +[0-9]+ +[0-9]+ +(terminated|truncated)/ { print $2, $4 }' "$tmp/out" >"$tmp/shipped"
expect_rc 0 "$bin" record --config configs/hopper-ppo.yaml --task hopper-sparse3 \
  --policy demos/experts/hopper-ppo.snap --episodes 3 --action-noise 0.1 --seed 1 --out "$tmp/h.h5"
expect_rc 0 "$bin" info "$tmp/h.h5"
awk '/^ +[0-9]+ +[0-9]+ +(terminated|truncated)/ { print $2, $4 }' "$tmp/out" >"$tmp/recorded"
[ -s "$tmp/shipped" ] || fail "no episode rows in info output"
diff "$tmp/shipped" "$tmp/recorded" || fail "recording from demos/experts/hopper-ppo.snap does not reproduce demos/hopper-sparse3.h5"
# The expert itself is an expert: noiseless dense Hopper returns well above the demonstrations.
expect_rc 0 "$bin" record --config configs/hopper-ppo.yaml --task hopper \
  --policy demos/experts/hopper-ppo.snap --episodes 2 --seed 100 --out "$tmp/e.h5"
expect_rc 0 "$bin" info "$tmp/e.h5"
mean=$(awk '/^mean dense return:/ { print $4 }' "$tmp/out")
awk -v m="$mean" 'BEGIN { exit !(m > 2000) }' || fail "expert mean dense return $mean <= 2000"
echo "PASS"
