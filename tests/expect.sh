# Shared by the shell tests (sourced): a scratch folder and the checks that count failures.
#   fail MESSAGE...                          count a failure
#   expect_code CODE DESCRIPTION COMMAND...  run COMMAND (out/err in $tmp), its exit must be CODE
#   expect_err TEXT DESCRIPTION              the last command's stderr holds TEXT
#   finish SUMMARY                           print SUMMARY and exit 1 if anything failed
failures=0
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
expect_code() {
  local want="$1" what="$2"; shift 2
  "$@" >"$tmp/out" 2>"$tmp/err"
  local got=$?
  [ "$got" -eq "$want" ] || fail "$what: exit $got, expected $want ($(head -c 400 "$tmp/err"))"
}
expect_err() { grep -q -- "$1" "$tmp/err" || fail "$2: stderr lacks '$1' ($(head -c 400 "$tmp/err"))"; }
finish() {
  echo "$1"
  exit $((failures > 0))
}
