# Two "hosts" on one machine, for the tests that need several: network namespaces joined by a
# veth pair with addresses the test assigns itself (NET.1 and NET.2 inside namespaces it made;
# nothing leaves the machine). Needs root (CAP_NET_ADMIN) and iproute2.
#   source tests/common/netns.sh
#   netns_pair NS_A NS_B VETH_A VETH_B NET     make them; NS_A gets NET.1, NS_B NET.2 (1: failed)
#   netns_hosts SWITCH IFACE NET NS...         any number of hosts on one switch: a bridge in
#                                              namespace SWITCH, the i-th NS (from 1) reaching it
#                                              through its own IFACE with address NET.i (the same
#                                              IFACE name in every host, so one profile serves all)
#   netns_cyclone_profile FILE IFACE PEER...   a Cyclone profile: IFACE only, no multicast,
#                                              unicast discovery of the PEER addresses
#   netns_sshd NS ADDR DIR                     an sshd of NS listening on ADDR:22 with the keys
#                                              of netns_ssh_keys DIR (its own config, pid file and
#                                              log in DIR; nothing under /etc/ssh or ~/.ssh)
#   netns_ssh_keys DIR ADDR...                 in DIR: a host key, a user key, authorized_keys,
#                                              known_hosts for the ADDRs and ssh_config (ssh -F)
#   netns_teardown NS...                       TERM, then KILL, what runs in them; delete them

netns_pair() {
  local a=$1 b=$2 va=$3 vb=$4 net=$5
  ip netns add "$a" && ip netns add "$b" || return 1
  ip link add "$va" type veth peer name "$vb" || return 1
  ip link set "$va" netns "$a" && ip link set "$vb" netns "$b" || return 1
  ip -n "$a" addr add "$net.1/24" dev "$va" && ip -n "$b" addr add "$net.2/24" dev "$vb" || return 1
  ip -n "$a" link set lo up && ip -n "$b" link set lo up || return 1
  ip -n "$a" link set "$va" up && ip -n "$b" link set "$vb" up
}

netns_hosts() {
  local switch=$1 iface=$2 net=$3 i=0 ns
  shift 3
  ip netns add "$switch" || return 1
  ip -n "$switch" link add br0 type bridge && ip -n "$switch" link set br0 up || return 1
  for ns in "$@"; do
    i=$((i + 1))
    ip netns add "$ns" || return 1
    # Both ends are made inside the namespaces: nothing appears in the caller's namespace.
    ip -n "$ns" link add "$iface" type veth peer name "port$i" netns "$switch" || return 1
    ip -n "$switch" link set "port$i" master br0 && ip -n "$switch" link set "port$i" up || return 1
    ip -n "$ns" addr add "$net.$i/24" dev "$iface" || return 1
    ip -n "$ns" link set lo up && ip -n "$ns" link set "$iface" up || return 1
  done
}

netns_ssh_keys() {
  local dir=$1 addr
  shift
  mkdir -p "$dir" && chmod 700 "$dir" || return 1
  ssh-keygen -q -t ed25519 -N '' -C apprentice-test-host -f "$dir/host_key" || return 1
  ssh-keygen -q -t ed25519 -N '' -C apprentice-test-user -f "$dir/user_key" || return 1
  cp "$dir/user_key.pub" "$dir/authorized_keys" && chmod 600 "$dir/authorized_keys" || return 1
  : >"$dir/known_hosts"
  for addr in "$@"; do echo "$addr $(cut -d' ' -f1-2 "$dir/host_key.pub")" >>"$dir/known_hosts"; done
  cat >"$dir/ssh_config" <<CONF
Host *
  User $(id -un)
  IdentityFile $dir/user_key
  IdentitiesOnly yes
  UserKnownHostsFile $dir/known_hosts
  GlobalKnownHostsFile /dev/null
  StrictHostKeyChecking yes
  BatchMode yes
  ConnectTimeout 10
  ServerAliveInterval 5
  ServerAliveCountMax 3
  LogLevel ERROR
CONF
}

netns_sshd() {
  local ns=$1 addr=$2 dir=$3
  cat >"$dir/sshd_config.$ns" <<CONF
ListenAddress $addr:22
HostKey $dir/host_key
PidFile $dir/sshd.$ns.pid
AuthorizedKeysFile $dir/authorized_keys
AllowUsers $(id -un)
PubkeyAuthentication yes
PasswordAuthentication no
KbdInteractiveAuthentication no
PermitRootLogin prohibit-password
UsePAM no
StrictModes no
Subsystem sftp internal-sftp
LogLevel VERBOSE
CONF
  # sshd wants its privilege separation directory even with a private config (Debian makes it
  # when its own service starts, which a test machine may never do).
  [ -d /run/sshd ] || mkdir -p -m 755 /run/sshd || return 1
  ip netns exec "$ns" /usr/sbin/sshd -f "$dir/sshd_config.$ns" -E "$dir/sshd.$ns.log" || return 1
}

netns_cyclone_profile() {
  local file=$1 iface=$2 peers="" p
  shift 2
  for p in "$@"; do peers+="<Peer address=\"$p\"/>"; done
  cat >"$file" <<XML
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces><NetworkInterface name="$iface"/></Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <Peers>$peers</Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
XML
}

netns_teardown() {
  local ns pids
  for ns in "$@"; do
    pids=$(ip netns pids "$ns" 2>/dev/null)
    [ -n "$pids" ] && kill -TERM $pids 2>/dev/null
  done
  sleep 1
  for ns in "$@"; do
    pids=$(ip netns pids "$ns" 2>/dev/null)
    [ -n "$pids" ] && kill -KILL $pids 2>/dev/null
    ip netns del "$ns" 2>/dev/null
  done
  return 0
}
