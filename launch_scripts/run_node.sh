#!/usr/bin/env bash
# Runs quartic_gait_node where no ROS 2 is installed (builds it first if needed).
#
#   launch_scripts/run_node.sh [--domain N] [--localhost] [--params-file FILE] [-- MORE_ROS_ARGS...]
#
# Defaults: domain $ROS_DOMAIN_ID (else 0), the parameter file beside this script.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(dirname "$here")"
params="$here/quartic_gait_node.yaml"
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --domain) export ROS_DOMAIN_ID="$2"; shift 2 ;;
    --localhost) export ROS_LOCALHOST_ONLY=1; shift ;;
    --params-file) params="$2"; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) sed -n 2,7p "$0"; exit 0 ;;
    *) echo "run_node.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
bin="${QG_NODE_BIN:-$root/target/release/quartic_gait_node}"
if [ ! -x "$bin" ]; then
  (cd "$root" && cargo build --release --bin quartic_gait_node)
fi
exec "$bin" --ros-args --params-file "$params" "${extra[@]}"
