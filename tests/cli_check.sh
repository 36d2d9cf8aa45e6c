# What the command-line contract tests share (sourced): a scratch folder $work removed at exit,
# `check DESCRIPTION COMMAND...` counting passes and failures, and `finish` to report them and
# set the exit status.
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
passes=0
check() {
  local what="$1"; shift
  if "$@"; then passes=$((passes + 1)); else echo "FAIL: $what"; failures=$((failures + 1)); fi
}
finish() {
  echo "$passes passed, $failures failed"
  [ "$failures" -eq 0 ]
}
