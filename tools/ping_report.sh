#!/usr/bin/env bash
# Measures seal-ping throughput and latency for 64 KiB, 1 MiB and 4 MiB frames at 10 Hz over
# UDPv4 and shared memory (two processes each) and prints a Markdown table.
# Usage: tools/ping_report.sh [BUILD_DIR] [COUNT]
set -euo pipefail
build=${1:-build}
count=${2:-100}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
printf '| transport | frame | received | lost | latency p50 [ms] | latency p99 [ms] | throughput [MB/s] |\n'
printf '|---|---|---|---|---|---|---|\n'
domain=80
for transport in udp shm; do
  for size in 64KiB 1MiB 4MiB; do
    domain=$((domain + 1))
    "$build/bin/seal-ping" --role both --transport "$transport" --size "$size" --rate 10 \
      --count "$count" --domain "$domain" --quiet --json "$out/r.json" || true
    python3 - "$out/r.json" "$transport" "$size" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
lat = r.get("latency_ms", {})
print(f"| {sys.argv[2]} | {sys.argv[3]} | {r['received']}/{r['expected']} | {r['lost']} | "
      f"{lat.get('p50', float('nan')):.3f} | {lat.get('p99', float('nan')):.3f} | "
      f"{r.get('throughput_MBps', 0):.2f} |")
PY
  done
done
