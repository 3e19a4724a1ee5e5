#!/usr/bin/env bash
# Removes the namespaces made by netns-up.sh with the same --prefix (and, with them, their veth
# pairs and the bridge). Processes still running inside those namespaces are sent SIGTERM, then
# SIGKILL after 2 s. Only namespaces listed in DIR/P.list are touched.
#
#   netns-down.sh [--prefix P] [--state-dir DIR]
#
# Exit codes: 0 ok (also when nothing was up), 2 usage.
set -uo pipefail

prefix="seal"
state_dir="/run/seal-netns"
while [ $# -gt 0 ]; do
  case "$1" in
    --prefix) prefix="${2:?--prefix needs a value}"; shift 2 ;;
    --state-dir) state_dir="${2:?--state-dir needs a value}"; shift 2 ;;
    -h|--help) sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "netns-down: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
list="$state_dir/$prefix.list"
[ -f "$list" ] || exit 0

mapfile -t namespaces < "$list"
pids=()
for ns in "${namespaces[@]}"; do
  [ -n "$ns" ] || continue
  while read -r pid; do [ -n "$pid" ] && pids+=("$pid"); done < <(ip netns pids "$ns" 2>/dev/null)
done
if [ ${#pids[@]} -gt 0 ]; then
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  for _ in $(seq 1 20); do
    alive=0
    for pid in "${pids[@]}"; do kill -0 "$pid" 2>/dev/null && alive=1; done
    [ "$alive" -eq 0 ] && break
    sleep 0.1
  done
  for pid in "${pids[@]}"; do kill -KILL "$pid" 2>/dev/null || true; done
fi
for ns in "${namespaces[@]}"; do
  [ -n "$ns" ] || continue
  ip netns del "$ns" 2>/dev/null || true
done
rm -f "$list"
