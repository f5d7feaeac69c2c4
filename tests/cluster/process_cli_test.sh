#!/usr/bin/env bash
# The four process binaries share one command-line contract (core/runtime/process_main.h):
# --help exits 0 and lists the common options, any usage error exits 2, a config error exits 2
# naming the field, a missing run config exits 1 after its timeout. And `apprentice-learner
# --plan` says which configs need a discriminator process (the launcher relies on it).
#   process_cli_test.sh BIN_DIR SOURCE_DIR
set -uo pipefail
bin=$1 src=$2
out=$(mktemp)
trap 'rm -f "$out"' EXIT
EXPECT_TIMEOUT=30
source "$src/tests/common/expect.sh"

for b in apprentice-actor apprentice-learner apprentice-replay-server apprentice-discriminator; do
  expect 0 "$b --help" "$bin/$b" --help
  grep -q -- "--config" "$out" || fail "$b --help does not list --config"
  grep -q -- "--secure" "$out" || fail "$b --help does not list --secure"
  expect 2 "$b with an unknown option" "$bin/$b" --no-such-option
  expect 2 "$b with a non-numeric --domain" "$bin/$b" --domain many
done
expect 2 "the learner without --config" "$bin/apprentice-learner" --run x
expect 2 "the actor without --config or --run" "$bin/apprentice-actor"
expect 2 "the discriminator without --config or --run" "$bin/apprentice-discriminator"
expect 2 "the replay server with a missing config file" "$bin/apprentice-replay-server" --config /nonexistent.yaml
grep -q "/nonexistent.yaml" "$out" || fail "the missing config file is not named"
expect 1 "an actor whose run config never comes" "$bin/apprentice-actor" --run "cli-test-$$" --config-timeout 0.5
grep -q "no run config" "$out" || fail "the actor does not say that no run config arrived"

plan() { "$bin/apprentice-learner" --plan --log-level warn "$@" 2>&1; }
[ "$(plan --config "$src/configs/default.yaml" | grep '^discriminator=')" = "discriminator=0" ] ||
  fail "the default config should need no discriminator"
[ "$(plan --config "$src/configs/hopper-sparse3-pofd-ppo.yaml" | grep '^discriminator=')" = "discriminator=1" ] ||
  fail "POfD needs a discriminator"
[ "$(plan --config "$src/configs/default.yaml" --set learner.shaping.schedule=linear \
      --set learner.shaping.lambda1_final=0.3 | grep '^discriminator=')" = "discriminator=1" ] ||
  fail "a λ1 schedule from 0 to 0.3 needs a discriminator"
[ "$(plan --config "$src/configs/hopper-sparse3-pofd-ppo.yaml" | grep '^algorithm=')" = "algorithm=pofd-ppo" ] ||
  fail "--plan does not print the algorithm"
expect 2 "--plan with a bad field" "$bin/apprentice-learner" --plan --config "$src/configs/default.yaml" --set learner.shaping.lambda1=-2
grep -q "lambda1" "$out" || fail "--plan does not name learner.shaping.lambda1"
# The replay server's plan checks the rate limiter's bounds (8 updates per env step need more
# error_buffer than the config's 30000).
expect 2 "--plan with a rate limiter that could not start" "$bin/apprentice-replay-server" --plan \
  --config "$src/configs/insertion-ddpgfd.yaml" --set replay.tables.prioritized.samples_per_insert=2048
grep -q "replay.tables.prioritized: rate limiter: error_buffer" "$out" ||
  fail "the replay server's --plan does not name the table and error_buffer: $(cat "$out")"
expect 0 "--plan of the same config with enough error_buffer" "$bin/apprentice-replay-server" --plan \
  --config "$src/configs/insertion-ddpgfd.yaml" --set replay.tables.prioritized.samples_per_insert=2048 \
  --set replay.tables.prioritized.error_buffer=120000

[ "$failures" = 0 ] || { echo "$failures check(s) failed"; exit 1; }
echo "PASS: process command lines"
