# Helpers of the shell tests that check exit codes and messages. Source it after setting
# $out (the file that holds the last command's output) and, optionally, $EXPECT_TIMEOUT (s).
#   expect CODE DESCRIPTION COMMAND...   runs COMMAND (output in $out), fails unless it exits CODE
#   says TEXT                           fails unless the last output contains TEXT
#   fail MESSAGE                        records a failure and shows the output's last lines
# The test ends with: [ "$failures" = 0 ] || exit 1
failures=0
fail() { echo "FAIL: $*"; sed 's/^/  | /' "$out" | tail -n 8; failures=$((failures + 1)); }
expect() {
  local want=$1 what=$2; shift 2
  timeout "${EXPECT_TIMEOUT:-60}" "$@" >"$out" 2>&1
  local got=$?
  [ "$got" = "$want" ] || fail "$what: exit $got, expected $want ($*)"
}
says() { grep -qF -- "$1" "$out" || fail "expected the message to contain: $1"; }
