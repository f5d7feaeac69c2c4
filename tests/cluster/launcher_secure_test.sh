#!/usr/bin/env bash
# The launcher's DDS Security. With --hosts it is secure by default: it makes the run's
# certificates, starts every process with its role's identity, copies only the actor identity to
# the actor host and starts the remote actor with it; the run trains and stops cleanly (the
# launcher's own apprentice-ctl is the operator), and apprentice-ctl without credentials reaches
# no process. The actor host is a stand-in: ssh and scp shims that run on this machine (into a
# directory of its own), so nothing leaves 127.0.0.1.
#   launcher_secure_test.sh SOURCE_DIR
set -uo pipefail
cd "$1"
name=launcher-secure-test-$$
tmp=$(mktemp -d /tmp/apprentice-launcher-secure.XXXXXX)
log=$tmp/launch.log
launcher=""
cleanup() {
  [ -n "$launcher" ] && kill -TERM "$launcher" 2>/dev/null && wait "$launcher" 2>/dev/null
  rm -rf "runs/$name" "$tmp"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*"
  tail -n 20 "$log"
  for f in runs/"$name"/logs/*.log; do echo "--- $f"; tail -n 8 "$f"; done
  exit 1
}

mkdir -p "$tmp/shim" "$tmp/host"
ln -s "$PWD/build" "$tmp/host/build"  # the actor host's checkout: this build
cat >"$tmp/shim/ssh" <<'SH'
#!/usr/bin/env bash
# ssh HOST COMMAND: runs COMMAND here.
shift
exec bash -c "$*"
SH
cat >"$tmp/shim/scp" <<'SH'
#!/usr/bin/env bash
# scp [OPTIONS] FILE... HOST:DIR: copies here (modes kept, as scp -p).
args=()
for a in "$@"; do [[ "$a" == -* ]] || args+=("$a"); done
dest=${args[-1]}
unset 'args[-1]'
exec cp -p "${args[@]}" "${dest#*:}"
SH
chmod +x "$tmp/shim/ssh" "$tmp/shim/scp"
echo "stand-in-host 1 1 $tmp/host" >"$tmp/hosts"
cat >"$tmp/config.yaml" <<YAML
run: {name: $name, seed: 3}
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

env -u APPRENTICE_DDS_SECURITY -u APPRENTICE_DDS_IDENTITY PATH="$tmp/shim:$PATH" \
  scripts/launch_cluster.sh --no-setup --quiet --config "$tmp/config.yaml" --cores 1 \
  --hosts "$tmp/hosts" --seconds 8 >"$log" 2>&1 &
launcher=$!
# Once the remote actor has delivered chunks, a Control without credentials must reach no one.
remote_log=runs/$name/logs/actor-stand-in-host-0-0.log
for _ in $(seq 300); do
  grep -q "waiting up to" "$remote_log" 2>/dev/null && [ -s "runs/$name/monitor.csv" ] && break
  kill -0 "$launcher" 2>/dev/null || break
  sleep 0.1
done
env -u APPRENTICE_DDS_SECURITY build/bin/apprentice-ctl --run "$name" stop --timeout 2 >"$tmp/ctl.log" 2>&1
[ $? = 1 ] || { cat "$tmp/ctl.log"; fail "apprentice-ctl without credentials reached the secure run"; }
wait "$launcher"
status=$?
launcher=""
[ "$status" = 0 ] || fail "the secure launch exited with $status"
grep -q "DDS Security on" "$log" || fail "--hosts did not turn DDS Security on"
grep -q "status=time budget reached" "$log" || fail "the run did not reach its time budget (stopped early?)"
updates=$(sed -n 's/.*learner_updates=\([0-9]*\).*/\1/p' "$log")
[ "${updates:-0}" -gt 0 ] || fail "the learner made no update under DDS Security"
for f in ca.pem ca.key governance.p7s permissions.p7s learner.key replay.key operator.key actor.key; do
  [ -s "runs/$name/certs/$f" ] || fail "runs/$name/certs/$f was not made"
done
remote_certs=$tmp/host/runs/$name/certs
[ "$(cd "$remote_certs" && ls | sort | tr '\n' ' ')" = "actor.key actor.pem ca.pem governance.p7s permissions.p7s " ] ||
  fail "the actor host got other files than the actor identity and the public run material: $(ls "$remote_certs")"
delivered=$(sed -n 's/.* \([0-9]*\) chunks delivered.*/\1/p' "$remote_log" | tail -n 1)
[ "${delivered:-0}" -gt 0 ] || fail "the remote actor delivered no chunk"
echo "launcher_secure_test: ok (learner updates $updates, remote actor chunks $delivered)"; grep "^RESULT" "$log"
