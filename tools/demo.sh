#!/usr/bin/env bash
# `make demo`: the main job on the embedded default.
# Until the agents land this is the DDS loopback demo: seal-ping over UDPv4 and shared memory.
set -euo pipefail
build=${1:-build}
bin="$build/bin"
echo "== seal-ping: 1 MiB CameraFrames at 10 Hz, two processes =="
"$bin/seal-ping" --role both --size 1MiB --rate 10 --count 50 --transport udp --domain 90
"$bin/seal-ping" --role both --size 1MiB --rate 10 --count 50 --transport shm --domain 91
