#!/usr/bin/env bash
# Drives the apprentice-demos binary as a user would: help and usage errors with their exit
# codes, info on every shipped file, script and merge, and `record` from the shipped Hopper
# expert snapshot: two recordings on this machine are the same file byte for byte, and they
# match the shipped hopper-sparse3 demonstrations episode for episode within a tolerance (the
# shipped file was recorded on another CPU; see below).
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

# Recording from the shipped expert, twice on this machine with the same seed and noise: the
# same bytes (the writer stores no times; tests/demos/hdf5_test.cc).
record_hopper() {  # out
  expect_rc 0 "$bin" record --config configs/hopper-ppo.yaml --task hopper-sparse3 \
    --policy demos/experts/hopper-ppo.snap --episodes 3 --action-noise 0.1 --seed 1 --out "$1"
}
record_hopper "$tmp/h.h5"
record_hopper "$tmp/h2.h5"
cmp "$tmp/h.h5" "$tmp/h2.h5" || fail "two recordings from demos/experts/hopper-ppo.snap with the same seed differ"

# ... and the shipped file is what that recipe gives, within a tolerance. It cannot be bit for
# bit: the policy's matrix products go through OpenBLAS, which picks its sgemm kernel by CPU
# (AVX2 on one machine, AVX-512 on another), and Hopper's contacts amplify the last-bit
# differences over an episode. Measured with every kernel this OpenBLAS offers on one machine
# (OPENBLAS_CORETYPE Prescott, Nehalem, Sandybridge, Haswell, Zen, SkylakeX): the two episodes
# that fall (278 and 337 steps) agree to the hundredth, the 1000-step one ranges 3337.40-3345.88
# (±0.25 % of the shipped 3339.05). Required here: the same task, dims, source and episode
# count, the same end (terminated/truncated) per episode, steps within 2 % and the dense return
# within 2 % relative per episode: 8x the measured spread, while a changed recipe (config,
# noise, seed, snapshot or task) moves the returns far more.
summary() {  # file -> header lines without the file name, then "steps end dense" per episode
  expect_rc 0 "$bin" info "$1"
  grep -E '^(task|source|obs_dim|act_dim|episodes):' "$tmp/out"
  awk '/^ +[0-9]+ +[0-9]+ +(terminated|truncated)/ { print $2, $3, $4 }' "$tmp/out"
}
summary demos/hopper-sparse3.h5 >"$tmp/shipped"
summary "$tmp/h.h5" >"$tmp/recorded"
grep -qE '^[0-9]+ (terminated|truncated) ' "$tmp/shipped" || fail "no episode rows in info output"
diff <(grep ':' "$tmp/shipped") <(grep ':' "$tmp/recorded") ||
  fail "recording from demos/experts/hopper-ppo.snap: task, source, dims or episode count differ from demos/hopper-sparse3.h5"
paste -d' ' <(grep -v ':' "$tmp/shipped") <(grep -v ':' "$tmp/recorded") | awk '
  function abs(x) { return x < 0 ? -x : x }
  {
    e = NR - 1
    if ($2 != $5) { printf "episode %d: %s, shipped %s\n", e, $5, $2; bad = 1 }
    if (abs($4 - $1) > 0.02 * $1) { printf "episode %d: %d steps, shipped %d (more than 2 %%)\n", e, $4, $1; bad = 1 }
    if (abs($6 - $3) > 0.02 * abs($3) + 0.01) {
      printf "episode %d: dense return %s, shipped %s (more than 2 %%)\n", e, $6, $3; bad = 1
    }
  }
  END { exit bad }' ||
  fail "recording from demos/experts/hopper-ppo.snap is not within tolerance of demos/hopper-sparse3.h5"

# The expert itself is an expert: noiseless dense Hopper, 5 episodes (seeds 100-104). Shipped
# expert, every kernel above: one episode falls at ~1384, four reach 1000 steps at ~3330 (mean
# ~2940); a mean above 2000 still holds if a second one fell.
expect_rc 0 "$bin" record --config configs/hopper-ppo.yaml --task hopper \
  --policy demos/experts/hopper-ppo.snap --episodes 5 --seed 100 --out "$tmp/e.h5"
expect_rc 0 "$bin" info "$tmp/e.h5"
mean=$(awk '/^mean dense return:/ { print $4 }' "$tmp/out")
awk -v m="$mean" 'BEGIN { exit !(m > 2000) }' || fail "expert mean dense return $mean <= 2000"
echo "PASS"
