#!/usr/bin/env bash
# The one entry point for benchmarks: scripts/bench.sh NAME runs scripts/bench/NAME.sh, which
# prints its figures and ends with one line "RESULT NAME key=value ...".
set -euo pipefail
cd "$(dirname "$0")/.."
if [ $# -lt 1 ] || [ "$1" = -h ] || [ "$1" = --help ]; then
  echo "usage: scripts/bench.sh NAME [ARGS...]"
  echo "benchmarks:"
  for f in scripts/bench/*.sh; do
    [ -e "$f" ] || continue
    printf '  %-12s %s\n' "$(basename "$f" .sh)" "$(sed -n '2s/^# //p' "$f")"
  done
  exit $(( $# < 1 ? 2 : 0 ))
fi
name=$1; shift
script=scripts/bench/$name.sh
[ -f "$script" ] || { echo "bench.sh: no benchmark named '$name' (scripts/bench.sh --help lists them)" >&2; exit 2; }
scripts/setup.sh --bench
export CYCLONEDDS_URI="file://$PWD/deploy/cyclonedds-loopback.xml"
exec bash "$script" "$@"
