#!/usr/bin/env bash
# Makes the DDS Security material of one run under RUN_DIR/certs: a run CA (identity CA and
# permissions CA at once), one identity certificate and private key per role, and the governance
# and permissions documents signed by the CA (S/MIME). Idempotent: what exists is reused (a run
# keeps its identities across launches); --force makes everything anew.
#
#   scripts/make_certs.sh RUN_DIR [--force] [--days N]
#
# Roles (file names RUN_DIR/certs/ROLE.pem and ROLE.key, subject CN=ROLE,O=apprentice):
#   replay learner discriminator actor evaluator operator (apprentice-ctl, apprentice-monitor)
# Access rules (permissions.xml, domains 0-230: a secure run needs dds.domain <= 229; every partition):
#   learner        publishes policy weights, sample requests, priority updates, the run config
#   replay         publishes sample replies
#   actor          publishes trajectory chunks
#   discriminator  publishes discriminator weights
#   operator       publishes Control
#   every role     publishes its own stats (actors and the evaluator also episode results) and
#                  may read the stats, episode, Control and run config topics; each role reads
#                  only the data topics it consumes.
# Governance (governance.xml): unauthenticated participants are ignored; discovery and
# liveliness are encrypted; the payloads of weights, chunks, sample requests/replies and priority
# updates are encrypted, every other payload is signed, so no sample can be forged or altered on
# the wire; weights, Control and the run config also carry receiver-specific MACs (origin
# authentication), so not even a role that reads them can forge them. Which file goes to which
# host: deploy/README.md.
# Exit codes: 0 ok, 1 openssl failed, 2 usage.
set -euo pipefail

usage() { awk 'NR > 1 && !/^#/ { exit } NR > 1 { sub(/^# ?/, ""); print }' "$0"; }
run_dir="" force=0 days=3650
while [ $# -gt 0 ]; do
  case "$1" in
    --force) force=1; shift ;;
    --days) days=$2; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    -*) echo "make_certs.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
    *) [ -z "$run_dir" ] || { echo "make_certs.sh: one RUN_DIR only" >&2; exit 2; }; run_dir=$1; shift ;;
  esac
done
[ -n "$run_dir" ] || { usage >&2; exit 2; }
[[ "$days" =~ ^[1-9][0-9]*$ ]] || { echo "make_certs.sh: --days must be a positive integer" >&2; exit 2; }
command -v openssl >/dev/null || { echo "make_certs.sh: openssl not found (scripts/setup.sh installs it)" >&2; exit 1; }

dir=$run_dir/certs
roles=(replay learner discriminator actor evaluator operator)
# A run uses domains D and D + 1 (core/dds/node.h). Cyclone's access control accepts domain ids
# up to 230 only, so a secure run needs dds.domain <= 229.
max_domain=230
mkdir -p "$dir"
chmod 700 "$dir"
if [ "$force" = 1 ]; then
  rm -f "$dir"/*.pem "$dir"/*.key "$dir"/*.csr "$dir"/*.srl "$dir"/governance.* "$dir"/permissions.*
fi
log=$dir/openssl.log
: >"$log"
ssl() { openssl "$@" >>"$log" 2>&1 || { echo "make_certs.sh: openssl $1 failed; see $log" >&2; tail -n 5 "$log" >&2; exit 1; }; }
made=()

# The run CA. Its key signs every identity and both documents (S/MIME: digitalSignature); it is only needed where
# certificates are made (deploy/README.md).
if [ ! -s "$dir/ca.pem" ] || [ ! -s "$dir/ca.key" ]; then
  rm -f "$dir"/*.pem "$dir"/*.key "$dir"/governance.p7s "$dir"/permissions.p7s  # signed by the old CA
  ssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:prime256v1 -out "$dir/ca.key"
  ssl req -x509 -new -key "$dir/ca.key" -sha256 -days "$days" -subj "/O=apprentice/CN=apprentice run CA" \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" -out "$dir/ca.pem"
  made+=(ca)
fi

for role in "${roles[@]}"; do
  [ -s "$dir/$role.pem" ] && [ -s "$dir/$role.key" ] && continue
  ssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:prime256v1 -out "$dir/$role.key"
  ssl req -new -key "$dir/$role.key" -subj "/O=apprentice/CN=$role" -out "$dir/$role.csr"
  ssl x509 -req -in "$dir/$role.csr" -CA "$dir/ca.pem" -CAkey "$dir/ca.key" -CAcreateserial -sha256 \
    -days "$days" -out "$dir/$role.pem"
  rm -f "$dir/$role.csr"
  made+=("$role")
done
chmod 600 "$dir"/*.key

topics_xml() {  # topic names -> <topics> element
  printf '          <topics>\n'
  for t in "$@"; do printf '            <topic>%s</topic>\n' "$t"; done
  printf '          </topics>\n'
}
domains_xml() { printf '%s<domains><id_range><min>0</min><max>%d</max></id_range></domains>\n' "$1" "$max_domain"; }

# Topic names: core/dds/topics.h.
weights=apprentice_policy_weights disc_weights=apprentice_discriminator_weights
chunks=apprentice_trajectory request=apprentice_sample_request reply=apprentice_sample_reply
priority=apprentice_priority_update run_config=apprentice_run_config control=apprentice_control
episodes=apprentice_episodes limiter=apprentice_replay_limiter
stats=(apprentice_learner_stats apprentice_actor_stats apprentice_replay_stats apprentice_discriminator_stats)
readable_by_all=("${stats[@]}" "$episodes" "$control" "$run_config")

if [ ! -s "$dir/governance.p7s" ]; then
  {
    cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- apprentice: governance of one run (scripts/make_certs.sh). -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_domain_governance.xsd">
  <domain_access_rules>
    <domain_rule>
$(domains_xml "      ")
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
EOF
    # Per topic: the payload ENCRYPT (secret) or SIGN; the submessages (DATA, heartbeats,
    # acknowledgements) SIGN_WITH_ORIGIN_AUTHENTICATION where the readers include roles that must
    # not be able to forge the writer (an actor reads weights and Control, so it knows their
    # writers' keys; receiver-specific MACs keep it from forging them for the other readers), NONE
    # on the bulk topics whose readers are all trusted roles: the payload's AES-GCM tag already
    # stops forgery from outside, and a submessage MAC on every chunk halves the chunk rate.
    while read -r t kind meta; do
      cat <<EOF
        <topic_rule>
          <topic_expression>$t</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>$meta</metadata_protection_kind>
          <data_protection_kind>$kind</data_protection_kind>
        </topic_rule>
EOF
    done <<EOF
$weights ENCRYPT SIGN_WITH_ORIGIN_AUTHENTICATION
$disc_weights ENCRYPT SIGN_WITH_ORIGIN_AUTHENTICATION
$control SIGN SIGN_WITH_ORIGIN_AUTHENTICATION
$run_config SIGN SIGN_WITH_ORIGIN_AUTHENTICATION
$chunks ENCRYPT NONE
$request ENCRYPT NONE
$reply ENCRYPT NONE
$priority ENCRYPT NONE
* SIGN SIGN
EOF
    cat <<EOF
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF
  } >"$dir/governance.xml"
  ssl smime -sign -in "$dir/governance.xml" -text -out "$dir/governance.p7s" -signer "$dir/ca.pem" -inkey "$dir/ca.key"
  made+=(governance)
fi

grant() {  # role "publish topics" "subscribe topics"
  local role=$1 pub=$2 sub=$3
  # shellcheck disable=SC2086  # word lists on purpose
  cat <<EOF
    <grant name="$role">
      <subject_name>CN=$role,O=apprentice</subject_name>
      <validity><not_before>$not_before</not_before><not_after>$not_after</not_after></validity>
      <allow_rule>
$(domains_xml "        ")
        <publish>
$(topics_xml $pub)
          <partitions><partition>*</partition></partitions>
        </publish>
        <subscribe>
$(topics_xml $sub "${readable_by_all[@]}")
          <partitions><partition>*</partition></partitions>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
EOF
}

if [ ! -s "$dir/permissions.p7s" ]; then
  not_before=$(date -u -d '-1 day' +%Y-%m-%dT%H:%M:%S)
  not_after=$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)
  {
    cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<!-- apprentice: permissions of one run's roles (scripts/make_certs.sh). -->
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_permissions.xsd">
  <permissions>
EOF
    grant learner "$weights $request $priority $run_config apprentice_learner_stats" "$reply $chunks $disc_weights"
    grant replay "$reply apprentice_replay_stats $limiter" "$request $priority $chunks $limiter"
    grant discriminator "$disc_weights apprentice_discriminator_stats" "$chunks"
    grant actor "$chunks $episodes apprentice_actor_stats" "$weights $disc_weights"
    grant evaluator "$episodes apprentice_actor_stats" "$weights $disc_weights"
    grant operator "$control" "$weights $disc_weights"
    cat <<EOF
  </permissions>
</dds>
EOF
  } >"$dir/permissions.xml"
  ssl smime -sign -in "$dir/permissions.xml" -text -out "$dir/permissions.p7s" -signer "$dir/ca.pem" -inkey "$dir/ca.key"
  made+=(permissions)
fi

if ((${#made[@]})); then
  echo "make_certs.sh: made ${made[*]} in $dir"
else
  echo "make_certs.sh: reusing the certificates in $dir (--force to make new ones)"
fi
