#!/usr/bin/env bash
# DDS Security of a run (scripts/make_certs.sh, core/dds/security.h), over the loopback profile:
#  - every topic flows between the roles allowed to publish and read it;
#  - a participant without credentials reads nothing, and nothing it writes is received;
#  - the actor's identity cannot publish weights, Control or any other role's topic (its writers
#    are refused), so apprentice-ctl with the actor's identity fails too;
#  - apprentice-ctl with the operator identity pauses and stops a secure actor, and without
#    credentials it reaches no process.
# Usage: security_test.sh BIN_DIR SOURCE_DIR
set -uo pipefail
bin=$1 src=$2
tmp=$(mktemp -d /tmp/apprentice-security-test.XXXXXX)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null; done
  rm -rf "$tmp"
}
trap cleanup EXIT
out=$tmp/out
EXPECT_TIMEOUT=30
# shellcheck source=../common/expect.sh
source "$src/tests/common/expect.sh"
peer=$bin/security_peer
run=security-test-$$

for tool in apprentice-ctl apprentice-monitor; do
  expect 0 "$tool --help" "$bin/$tool" --help
  says "--secure"
  says "--identity"
done
expect 0 "make_certs.sh" "$src/scripts/make_certs.sh" "$tmp/run"
expect 0 "make_certs.sh again (reuses)" "$src/scripts/make_certs.sh" "$tmp/run"
says "reusing"
certs=$tmp/run/certs
as() {  # role command...: run with that role's identity
  local role=$1; shift
  APPRENTICE_DDS_SECURITY=$certs APPRENTICE_DDS_IDENTITY=$role "$@"
}
background() {  # log command...
  local log=$1; shift
  "$@" >"$log" 2>&1 &
  pids+=($!)
}

# Every topic published by the role allowed to (stopped at the end of the test).
background "$tmp/pub.learner" as learner "$peer" pub "$run" trusted-learner weights,request,priority,run_config,learner_stats 50
background "$tmp/pub.replay" as replay "$peer" pub "$run" trusted-replay reply,replay_stats 50
background "$tmp/pub.actor" as actor "$peer" pub "$run" trusted-actor chunk,episodes,actor_stats 50
background "$tmp/pub.discriminator" as discriminator "$peer" pub "$run" trusted-discriminator disc_weights,disc_stats 50
background "$tmp/pub.operator" as operator "$peer" pub "$run" trusted-operator control 50
# Forgers: one without credentials writing every topic, and the actor's identity writing the
# topics of the other roles.
background "$tmp/pub.intruder" "$peer" pub "$run" intruder all 50
background "$tmp/pub.forger" as actor "$peer" pub "$run" forger-actor weights,disc_weights,control,request,reply,priority,run_config 50
# An eavesdropper without credentials on every topic; it stops (and reports) once the trusted
# readers below have had everything, so it had at least as long as they did.
"$peer" sub "$run" eavesdropper all 50 >"$tmp/sub.eavesdropper" 2>&1 &
eavesdropper=$!
pids+=("$eavesdropper")

# Trusted readers, each until every one of its topics had a sample from a trusted writer.
background "$tmp/sub.operator" as operator "$peer" sub "$run" reader-operator \
  weights,disc_weights,control,run_config,episodes,learner_stats,actor_stats,replay_stats,disc_stats 40 --until-trusted
op=$!
background "$tmp/sub.replay" as replay "$peer" sub "$run" reader-replay request,priority,chunk 40 --until-trusted
rp=$!
background "$tmp/sub.learner" as learner "$peer" sub "$run" reader-learner reply 40 --until-trusted
ln=$!
for who in "operator:$op" "replay:$rp" "learner:$ln"; do
  wait "${who#*:}"
  code=$?
  out=$tmp/sub.${who%%:*}
  [ "$code" = 0 ] || fail "the ${who%%:*}'s reader did not get every one of its topics from the trusted writers"
  if grep -E '^received .* (intruder|forger)' "$out" >/dev/null; then
    fail "the ${who%%:*}'s reader received forged samples"
  fi
done
kill -TERM "$eavesdropper"
wait "$eavesdropper"
out=$tmp/sub.eavesdropper
[ "$(grep -c '^open ' "$out")" = 13 ] || fail "the eavesdropper could not even make its readers"
# It does hear the other participant without credentials (so its readers work), never a trusted one.
if grep -v '^received [a-z_]* intruder ' "$out" | grep '^received ' >/dev/null; then
  fail "a participant without credentials read a secure run"
fi
grep -q '^received weights intruder ' "$out" || fail "the eavesdropper heard nothing at all (nothing tested)"
out=$tmp/pub.forger
for t in weights disc_weights control request reply priority run_config; do
  grep -q "^denied $t: .*Not Allowed By Security" "$out" || fail "the actor's identity could create a $t writer"
done
out=$tmp/pub.intruder
[ "$(grep -c '^open ' "$out")" = 13 ] || fail "the writers without credentials were not even made (nothing tested)"
for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done

# apprentice-ctl and a real process: the operator identity is obeyed; no credentials, or the
# actor's identity, reach nothing.
actor_log=$tmp/actor.log
APPRENTICE_DDS_SECURITY=$certs "$bin/apprentice-actor" --config "$src/configs/default.yaml" \
  --set run.name="$run-ctl" --set run.dir="$tmp/run" --id actor-0 >"$actor_log" 2>&1 &
actor=$!
pids+=("$actor")
out=$tmp/out
expect 0 "apprentice-ctl pause (operator)" "$bin/apprentice-ctl" --run "$run-ctl" pause --secure "$certs" --timeout 20
says "sent pause to 1 process(es)"
expect 1 "apprentice-ctl stop without credentials" "$bin/apprentice-ctl" --run "$run-ctl" stop --timeout 2
says "no process of run '$run-ctl' is listening"
expect 1 "apprentice-ctl stop with the actor's identity" \
  "$bin/apprentice-ctl" --run "$run-ctl" stop --secure "$certs" --identity actor --timeout 2
says "Not Allowed By Security"
kill -0 "$actor" 2>/dev/null || fail "the actor stopped before the operator told it to"
expect 0 "apprentice-ctl resume (operator)" "$bin/apprentice-ctl" --run "$run-ctl" resume --secure "$certs" --timeout 20
expect 0 "apprentice-ctl stop (operator)" "$bin/apprentice-ctl" --run "$run-ctl" stop --secure "$certs" --timeout 20
says "sent stop to 1 process(es)"
for _ in $(seq 100); do kill -0 "$actor" 2>/dev/null || break; sleep 0.1; done
if kill -0 "$actor" 2>/dev/null; then
  out=$actor_log
  fail "the actor did not stop within 10 s of the operator's STOP"
else
  wait "$actor"
  code=$?
  out=$actor_log
  [ "$code" = 0 ] || fail "the actor exited with $code after STOP"
fi
out=$tmp/out
expect 2 "a secure process without its identity's files" env APPRENTICE_DDS_SECURITY="$tmp/nowhere" \
  "$bin/apprentice-ctl" --run "$run-ctl" stop --timeout 1
says "nowhere/ca.pem is missing"

[ "$failures" = 0 ] || exit 1
echo "security_test: ok"
