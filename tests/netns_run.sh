#!/usr/bin/env bash
# Runs a command inside a private network namespace with only loopback (multicast on), so the
# DDS discovery of the tests never leaves this machine. Falls back to running it directly
# (both sides are configured for 127.0.0.1 only anyway) when namespaces are not available.
#
#   tests/netns_run.sh CMD [ARGS...]
set -u
name="qg_test_$$"
cleanup() { ip netns del "$name" 2>/dev/null || true; }
if command -v ip >/dev/null 2>&1 && ip netns add "$name" 2>/dev/null; then
  trap cleanup EXIT INT TERM
  ip netns exec "$name" ip link set lo up &&
    ip netns exec "$name" ip link set lo multicast on &&
    ip netns exec "$name" ip route add 224.0.0.0/4 dev lo || { echo "netns setup failed" >&2; exit 1; }
  echo "netns_run: in private network namespace $name (loopback only)" >&2
  ip netns exec "$name" "$@"
  rc=$?
  exit $rc
else
  echo "netns_run: no network namespace available; running with 127.0.0.1-only DDS configuration" >&2
  export ROS_LOCALHOST_ONLY=1
  exec "$@"
fi
