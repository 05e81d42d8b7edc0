# Sourced by the bench scripts: the `--load N` option and the busy loops it starts.

# take_load_option DEFAULT ARGS...: sets LOAD from a leading `--load N` / `--load=N` (else
# DEFAULT) and ARGS to the arguments after it; exits 2 on a count that is not one.
take_load_option() {
  LOAD="$1"
  shift
  while [ $# -gt 0 ]; do
    case "$1" in
      --load) LOAD="${2:-}"; shift $(( $# > 1 ? 2 : 1 )) ;;
      --load=*) LOAD="${1#--load=}"; shift ;;
      *) break ;;
    esac
  done
  case "$LOAD" in ''|*[!0-9]*) echo "--load needs a count, got '$LOAD'" >&2; exit 2 ;; esac
  ARGS=("$@")
}

# start_busy_loops N SECONDS: N busy loops, each ended by `timeout` after SECONDS (so none
# outlives the script even if it is killed with SIGKILL); their pids are appended to BUSY.
start_busy_loops() {
  local i
  for ((i = 0; i < $1; i++)); do
    timeout "$2" sh -c 'while :; do :; done' &
    BUSY+=($!)
  done
}
