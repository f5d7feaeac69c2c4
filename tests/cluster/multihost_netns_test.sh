#!/usr/bin/env bash
# Three "hosts" on one machine, launched for real over ssh: network namespaces on one bridge
# (in a namespace of its own) with addresses this test assigns itself (10.78.x.0/24; nothing
# leaves the machine). Host 1 runs scripts/launch_cluster.sh --hosts (replay server, learner,
# evaluator, one local actor); hosts 2 and 3 each run their own sshd on their address, with a
# host key and a user key made here (private sshd config, ssh -F: nothing under /etc/ssh or
# ~/.ssh is read or changed). Each actor host has its own directory (its checkout: a link to
# this build), so the actor identity really is copied there by scp.
#   1. The launcher starts the remote actors through ssh (DDS Security on, the default with
#      --hosts), numbered after the local actor (actors 1 and 2 of 3); the run trains: the remote
#      actors' steps reach the replay server and they act with the learner's weights; at the
#      time budget the launcher stops them.
#   2. The launcher is killed with -9 while it trains: within 30 s no apprentice process is left
#      on any host.
# Passes when both hold and nothing is left behind: no apprentice process in any namespace, no
# sshd once the test stops its own, every namespace removed.
#   multihost_netns_test.sh BIN_DIR
# Exit 0 pass, 1 fail, 77 skipped (not root, or network namespaces cannot be made here).
set -uo pipefail
bin=$(cd "$1" && pwd)
root=$(cd "$(dirname "$0")/../.." && pwd)
[ "$(id -u)" = 0 ] || { echo "skipped: network namespaces need root"; exit 77; }
for tool in ip ssh scp ssh-keygen /usr/sbin/sshd; do
  command -v "$tool" >/dev/null || { echo "FAIL: $tool is missing; scripts/setup.sh installs it (iproute2, openssh-client, openssh-server)"; exit 1; }
done
probe=approbe$$
ip netns add "$probe" 2>/dev/null || { echo "skipped: cannot create a network namespace here (no CAP_NET_ADMIN?)"; exit 77; }
ip netns del "$probe"

id=$(($$ % 200 + 20))
net=10.78.$id
switch=apsw$$ hosts=(aph1$$ aph2$$ aph3$$)
iface=apn0
tmp=$(mktemp -d /tmp/apprentice-multihost.XXXXXX)
name=multihost-$$
launcher=""
source "$root/tests/common/netns.sh"
cleanup() {
  [ -n "$launcher" ] && kill -KILL "$launcher" 2>/dev/null
  netns_teardown "${hosts[@]}" "$switch"
  rm -rf "$root/runs/$name" "$root/runs/$name-kill" "$tmp"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*"
  for f in "$tmp"/*.log "$tmp"/ssh/*.log "$root/runs/$name"*/logs/actor-*.log "$root/runs/$name"*/logs/learner.log; do
    [ -f "$f" ] && { echo "--- $f"; tail -n 15 "$f"; }
  done
  exit 1
}
apprentice_in() {  # namespace -> "pid comm" of each apprentice process in it
  local p
  for p in $(ip netns pids "$1" 2>/dev/null); do
    case "$(cat "/proc/$p/comm" 2>/dev/null)" in apprentice*) echo "$p $(cat "/proc/$p/comm")" ;; esac
  done
}
sshd_in() {  # namespace -> pids of sshd processes in it
  local p
  for p in $(ip netns pids "$1" 2>/dev/null); do
    [ "$(cat "/proc/$p/comm" 2>/dev/null)" = sshd ] && echo "$p"
  done
}

netns_hosts "$switch" "$iface" "$net" "${hosts[@]}" || fail "cannot create the namespaces and their bridge"
netns_ssh_keys "$tmp/ssh" "$net.2" "$net.3" || fail "cannot make the ssh keys"
for i in 2 3; do
  netns_sshd "${hosts[$((i - 1))]}" "$net.$i" "$tmp/ssh" || fail "sshd of host $i did not start"
done
netns_cyclone_profile "$tmp/dds.xml" "$iface" "$net.1" "$net.2" "$net.3"
export APPRENTICE_SSH_OPTIONS="-F $tmp/ssh/ssh_config"
in_host() {  # i command...: run on host i with the run's DDS profile
  local ns=${hosts[$(($1 - 1))]}
  shift
  ip netns exec "$ns" env CYCLONEDDS_URI="file://$tmp/dds.xml" "$@"
}
# The sshds answer with their own host keys (strict checking against known_hosts made here).
for i in 2 3; do
  for _ in $(seq 50); do in_host 1 ssh $APPRENTICE_SSH_OPTIONS "$net.$i" true </dev/null 2>/dev/null && break; sleep 0.2; done
  in_host 1 ssh $APPRENTICE_SSH_OPTIONS "$net.$i" true </dev/null >"$tmp/ssh-$i.log" 2>&1 || fail "ssh to host $i ($net.$i) does not log in"
done

: >"$tmp/hosts"
for i in 2 3; do
  mkdir -p "$tmp/host$i"
  ln -s "$root/build" "$tmp/host$i/build"  # the host's checkout: this build
  echo "$net.$i 1 1 $tmp/host$i" >>"$tmp/hosts"
done
cat >"$tmp/config.yaml" <<YAML
run: {name: $name, seed: 1}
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
launch() {  # name seconds log: the launcher on host 1, in the background ($launcher)
  # One simple command, so $! is the launcher itself (ip and env exec it), not a subshell.
  ip netns exec "${hosts[0]}" env -u APPRENTICE_DDS_SECURITY -u APPRENTICE_DDS_IDENTITY \
    CYCLONEDDS_URI="file://$tmp/dds.xml" REMOTE_CYCLONEDDS_URI="file://$tmp/dds.xml" \
    "$root/scripts/launch_cluster.sh" --no-setup --no-video --quiet --config "$tmp/config.yaml" --name "$1" \
    --cores 1 --hosts "$tmp/hosts" --seconds "$2" >"$3" 2>&1 &
  launcher=$!
}
field() {  # stats.csv sender field -> the last value (0 if none)
  awk -F, -v s="$2" -v f="$3" '$4 == s && $7 == f { v = $8 } END { print v + 0 }' "$1" 2>/dev/null || echo 0
}

# 1. A run over ssh that trains and stops at its time budget.
launch "$name" 40 "$tmp/launch.log"
wait "$launcher"
status=$?
launcher=""
[ "$status" = 0 ] || fail "the launch over ssh exited with $status"
grep -q "status=time budget reached" "$tmp/launch.log" || fail "the run did not reach its time budget"
grep -q "DDS Security on" "$tmp/launch.log" || fail "--hosts did not turn DDS Security on"
updates=$(sed -n 's/.*learner_updates=\([0-9]*\).*/\1/p' "$tmp/launch.log")
[ "${updates:-0}" -gt 0 ] || fail "the learner made no update"
stats=$root/runs/$name/stats.csv
for i in 2 3; do
  actor=actor-$net.$i-0-0
  steps=$(field "$stats" "$actor" steps_published) version=$(field "$stats" "$actor" policy_version)
  [ "${steps%.*}" -gt 0 ] || fail "$actor (host $i) delivered no steps the replay server acknowledged"
  [ "${version%.*}" -gt 0 ] || fail "$actor (host $i) never acted with the learner's weights"
  echo "host $i: $actor delivered $steps steps and acts with policy v$version"
  # Each remote actor has its own index after the local one's (its env seeds, noise and shard).
  grep -q "actor $((i - 1)) of 3:" "$root/runs/$name/logs/actor-$net.$i-0-0.log" ||
    fail "$actor is not actor $((i - 1)) of 3: $(grep -m1 ' of [0-9]*:' "$root/runs/$name/logs/actor-$net.$i-0-0.log")"
  certs=$tmp/host$i/runs/$name/certs
  [ "$(cd "$certs" 2>/dev/null && ls | sort | tr '\n' ' ')" = "actor.key actor.pem ca.pem governance.p7s permissions.p7s " ] ||
    fail "host $i got other files than the actor identity and the public run material: $(ls "$certs" 2>&1)"
done
sleep 1  # an ssh session that just ended may take a moment to reap its command
for i in 1 2 3; do
  left=$(apprentice_in "${hosts[$((i - 1))]}")
  [ -z "$left" ] || fail "after the launcher stopped, host $i still runs: $left"
done
echo "run over ssh: $updates learner updates, remote actors stopped with the launcher"


# 2. The launcher killed with -9: no process may outlive it, on any host (the local ones get
#    their parent-death signal; the remote actors lose their ssh session).
launch "$name-kill" 120 "$tmp/launch-kill.log"
started=0
for _ in $(seq 120); do
  [ -n "$(apprentice_in "${hosts[1]}")" ] && [ -n "$(apprentice_in "${hosts[2]}")" ] && { started=1; break; }
  sleep 0.5
done
[ "$started" = 1 ] || fail "the second launch started no remote actor"
sleep 3
tr '\0' ' ' <"/proc/$launcher/cmdline" 2>/dev/null | grep -q "scripts/launch_cluster.sh " ||
  fail "pid $launcher is not the launcher: $(tr '\0' ' ' <"/proc/$launcher/cmdline" 2>/dev/null)"
kill -KILL "$launcher"
wait "$launcher" 2>/dev/null
launcher=""
gone=0
for _ in $(seq 60); do
  [ -z "$(apprentice_in "${hosts[0]}")$(apprentice_in "${hosts[1]}")$(apprentice_in "${hosts[2]}")" ] && { gone=1; break; }
  sleep 0.5
done
[ "$gone" = 1 ] || fail "30 s after kill -9 of the launcher, still running: host 1: $(apprentice_in "${hosts[0]}"); host 2: $(apprentice_in "${hosts[1]}"); host 3: $(apprentice_in "${hosts[2]}")"
echo "launcher killed with -9: every process on every host stopped"

# Nothing left: the test's sshds stop, then the namespaces go.
for i in 2 3; do kill -TERM "$(cat "$tmp/ssh/sshd.${hosts[$((i - 1))]}.pid")" 2>/dev/null; done
sleep 1
for ns in "${hosts[@]}" "$switch"; do
  [ -z "$(sshd_in "$ns")" ] || fail "an sshd is left in $ns"
  [ -z "$(ip netns pids "$ns" 2>/dev/null)" ] || fail "processes are left in $ns: $(ip netns pids "$ns")"
done
netns_teardown "${hosts[@]}" "$switch"
for ns in "${hosts[@]}" "$switch"; do
  ip netns list | grep -qw "$ns" && fail "namespace $ns was not removed"
done
echo "PASS: launch over ssh to 2 namespace hosts trained and stopped, also after kill -9 of the launcher; no sshd, no namespace left"
