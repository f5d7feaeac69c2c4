#!/usr/bin/env bash
# A hostile participant against a plain and a secure run, the cost of DDS Security, fuzzing.
# Usage: bench.sh security [FUZZ_SECONDS]
#
#  - tests/cluster/hostile_test.sh plain and secure (each a short default-config run on one core
#    with tests/cluster/hostile_peer publishing every forgery of the README's threat model): forged_fatal_plain is 1
#    when the plain run did not reach its budget with exit 0, forged_accepted_secure counts forged
#    samples that reached a secure process, crashes the process deaths in both;
#  - secure_chunk_ratio: secure / plain trajectory chunk rate, from a short
#    `scripts/bench/dds.sh --secure 3 1` (one round of 3 s);
#  - fuzz_execs: total executions of `scripts/fuzz.sh FUZZ_SECONDS` (default 10) when that
#    script exists, else "na".
set -uo pipefail
cd "$(dirname "$0")/../.."
fuzz_seconds=${1:-10}
log=$(mktemp -d /tmp/apprentice-bench-security.XXXXXX)
trap 'rm -rf "$log"' EXIT

value() {  # FILE KEY: KEY=value of the RESULT line in FILE
  sed -n "s/^RESULT .*[ ]$2=\([^ ]*\).*/\1/p" "$1" | tail -n 1
}
crashes=0
for mode in plain secure; do
  tests/cluster/hostile_test.sh "$mode" "$PWD" >"$log/$mode" 2>&1
  echo "hostile_test $mode: exit $? ($(grep '^RESULT' "$log/$mode" || tail -n 3 "$log/$mode"))"
  c=$(value "$log/$mode" crashes)
  crashes=$((crashes + ${c:-1}))  # no RESULT line: count it as a crash
done
forged_fatal_plain=$(value "$log/plain" forged_fatal)
forged_accepted_secure=$(value "$log/secure" forged_accepted)

bash scripts/bench/dds.sh --secure 3 1 >"$log/dds" 2>&1
secure_chunk_ratio=$(value "$log/dds" secure_chunk_ratio)
echo "dds --secure (1 round of 3 s): $(grep '^RESULT' "$log/dds" || tail -n 3 "$log/dds")"

fuzz_execs=na
if [ -f scripts/fuzz.sh ]; then
  bash scripts/fuzz.sh "$fuzz_seconds" >"$log/fuzz" 2>&1
  echo "fuzz.sh $fuzz_seconds: $(grep '^RESULT' "$log/fuzz" || tail -n 3 "$log/fuzz")"
  fuzz_execs=$(value "$log/fuzz" execs)
  c=$(value "$log/fuzz" crashes)
  crashes=$((crashes + ${c:-0}))
fi
echo "RESULT security forged_accepted_secure=${forged_accepted_secure:-na} forged_fatal_plain=${forged_fatal_plain:-na} crashes=$crashes fuzz_execs=${fuzz_execs:-na} secure_chunk_ratio=${secure_chunk_ratio:-na}"
