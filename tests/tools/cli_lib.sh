# SPDX-License-Identifier: MIT
# Helpers for the CLI smoke tests: source it, then call expect_exit / json_key.
set -u
BIN=$1
WORK=$2
rm -rf "$WORK" && mkdir -p "$WORK"
failures=0

# expect_exit CODE DESCRIPTION -- command...: runs the command, checks its exit code; stderr is
# kept in $WORK/last.err for expect_stderr.
expect_exit() {
  local want=$1 what=$2; shift 3
  "$@" >"$WORK/last.out" 2>"$WORK/last.err"
  local got=$?
  if [ "$got" != "$want" ]; then
    echo "FAIL: $what: exit $got, expected $want"; sed 's/^/  stderr: /' "$WORK/last.err" | head -5
    failures=$((failures + 1))
  else
    echo "ok: $what"
  fi
}

# expect_stderr PATTERN DESCRIPTION [multi]: the last command's stderr matches PATTERN (grep -E)
# and is one line (unless "multi": e.g. a parse error with a caret line under the expression).
expect_stderr() {
  if ! grep -qE -- "$1" "$WORK/last.err"; then
    echo "FAIL: $2: stderr does not match '$1':"; sed 's/^/  /' "$WORK/last.err" | head -5
    failures=$((failures + 1))
  elif [ "${3:-}" != multi ] && [ "$(wc -l < "$WORK/last.err")" -gt 1 ]; then
    echo "FAIL: $2: error message is not one line"; failures=$((failures + 1))
  fi
}

# json_check FILE PYTHON_EXPR DESCRIPTION: evaluates the expression with j = the parsed JSON.
json_check() {
  if ! python3 -c "import json,sys; j=json.load(open(sys.argv[1])); sys.exit(0 if ($2) else 1)" "$1"; then
    echo "FAIL: $3: JSON check '$2' on $1"; failures=$((failures + 1))
  else
    echo "ok: $3"
  fi
}

finish() {
  if [ "$failures" -ne 0 ]; then echo "$failures CLI check(s) failed"; exit 1; fi
  echo "all CLI checks passed"
}
