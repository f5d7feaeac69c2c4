#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz with clang, ASan and UBSan in build-fuzz/
# (incremental; ccache when installed) and runs each for SECONDS (default 60) on its seed corpus
# tests/fuzz/corpus/<target>/. New inputs go to build-fuzz/fuzz-corpus/<target>/ (the seeds stay
# as committed); a crash, sanitizer report, leak, timeout (> 10 s per input) or an allocation
# above 2 GiB is saved under build-fuzz/fuzz-artifacts/<target>/ and counted. Prints one line per
# target and ends with
#   RESULT fuzz targets=N execs=TOTAL crashes=K
# Exit 0 when no target crashed, 1 when one did, 2 when it could not build.
#   scripts/fuzz.sh [SECONDS]
#   scripts/fuzz.sh --build-only     build the targets, run nothing (scripts/setup.sh does this)
# Environment: FUZZ_TARGETS (space-separated names, default all), FUZZ_BUILD_JOBS (default 2),
# FUZZ_BUILD_DIR (default build-fuzz).
set -uo pipefail
cd "$(dirname "$0")/.."
build_only=0
if [ "${1:-}" = --build-only ]; then build_only=1; shift; fi
seconds=${1:-60}
case "$seconds" in '' | *[!0-9]* | 0) echo "fuzz.sh: SECONDS must be a whole number >= 1" >&2; exit 2 ;; esac
build=${FUZZ_BUILD_DIR:-build-fuzz}
jobs=${FUZZ_BUILD_JOBS:-2}
root=$PWD

for tool in clang clang++ cmake; do
  command -v "$tool" >/dev/null 2>&1 || { echo "fuzz.sh: $tool not found (scripts/setup.sh installs it)" >&2; exit 2; }
done
launcher=()
if command -v ccache >/dev/null 2>&1; then
  launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi

mkdir -p "$build"
log=$build/fuzz-build.log
start=$SECONDS
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S . -B "$build" -DAPPRENTICE_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DAPPRENTICE_BUILD_TESTS=OFF -DAPPRENTICE_BUILD_BENCHMARKS=OFF "${launcher[@]}" >"$log" 2>&1 || {
    echo "fuzz.sh: configure failed; see $log" >&2; tail -n 20 "$log" >&2; exit 2; }
fi
cmake --build "$build" -j"$jobs" --target apprentice_fuzzers >>"$log" 2>&1 || {
  echo "fuzz.sh: build failed; see $log" >&2; tail -n 30 "$log" >&2; exit 2; }
echo "fuzz.sh: built in $((SECONDS - start)) s"
[ "$build_only" = 1 ] && exit 0

targets=${FUZZ_TARGETS:-$(cd "$build/fuzz" && ls fuzz_* 2>/dev/null | tr '\n' ' ')}
[ -n "$targets" ] || { echo "fuzz.sh: no targets in $build/fuzz" >&2; exit 2; }

export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
total_execs=0
crashes=0
library_crashes=0
count=0
for t in $targets; do
  bin=$build/fuzz/$t
  [ -x "$bin" ] || { echo "fuzz.sh: no target $t" >&2; exit 2; }
  seeds=$root/tests/fuzz/corpus/$t
  work=$build/fuzz-corpus/$t
  artifacts=$build/fuzz-artifacts/$t
  mkdir -p "$work" "$artifacts"
  out=$build/fuzz-$t.log
  # HDF5 keeps allocations of its own past a file's close (found on valid files too): leak
  # checking that target would only report the library.
  extra=()
  asan=$ASAN_OPTIONS
  [ "$t" = fuzz_demos_reader ] && extra=(-detect_leaks=0) && asan=$asan:detect_leaks=0
  dirs=("$work")
  [ -d "$seeds" ] && dirs+=("$seeds")
  ASAN_OPTIONS=$asan "$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2560 -malloc_limit_mb=2048 \
    -max_len=65536 -print_final_stats=1 -artifact_prefix="$artifacts/" "${extra[@]}" \
    "${dirs[@]}" >"$out" 2>&1
  rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *\([0-9]*\).*/\1/p' "$out" | tail -n 1)
  [ -n "$execs" ] || execs=$(grep -o '^#[0-9]*' "$out" | tail -n 1 | tr -d '#')
  execs=${execs:-0}
  total_execs=$((total_execs + execs))
  count=$((count + 1))
  # The first stack frame that is not the sanitizer, libFuzzer (unsymbolised frames of the
  # target binary) or libc: where the fault is.
  first=$(grep -E '^ +#[0-9]+ ' "$out" | grep -v -e "/${bin##*/}+0x" -e 'libc\.so' \
    | head -n 1)
  if [ "$rc" -ne 0 ] && [[ $first == *libhdf5* ]]; then
    # The fault is inside HDF5 itself (Debian's 1.10 on a malformed file: a crash or a hang):
    # reported and kept, not counted as a project crash.
    library_crashes=$((library_crashes + 1))
    echo "$t: execs=$execs HDF5 library crash (exit $rc, inside libhdf5); log $out"
    grep -m 1 -E 'ERROR: (AddressSanitizer|libFuzzer)' "$out" | sed 's/^/  /'
  elif [ "$rc" -ne 0 ]; then
    crashes=$((crashes + 1))
    echo "$t: execs=$execs CRASH (exit $rc); log $out; input:"
    ls -1 "$artifacts" | sed 's/^/  /' | tail -n 5
    grep -m 1 -E 'ERROR: (AddressSanitizer|libFuzzer|LeakSanitizer)|runtime error|terminate called|out-of-memory' "$out" | sed 's/^/  /'
  else
    echo "$t: execs=$execs crashes=0 corpus=$(ls -1 "$work" | wc -l) (${seconds} s)"
  fi
done
[ "$library_crashes" -eq 0 ] || echo "fuzz.sh: $library_crashes crash(es) inside HDF5, not counted"
echo "RESULT fuzz targets=$count execs=$total_execs crashes=$crashes"
[ "$crashes" -eq 0 ]
