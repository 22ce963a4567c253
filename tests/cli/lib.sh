# Helpers of the end-to-end tests (sourced): a scratch folder $DIR removed
# at exit, fail, and run. The caller sets bin (the panoprep program) and
# case_name first.
DIR=$(mktemp -d /tmp/panoprep-cli.XXXXXX)
trap 'rm -rf "$DIR"' EXIT
fail() { echo "FAIL [$case_name]: $*" >&2; exit 1; }
# run EXPECTED_CODE ARGS...: runs panoprep, keeps stdout/stderr in $DIR.
run() {
  local want=$1
  shift
  "$bin" "$@" >"$DIR/stdout" 2>"$DIR/stderr"
  local got=$?
  [[ $got -eq $want ]] || fail "panoprep $* exited $got, expected $want; stderr: $(cat "$DIR/stderr")"
}
