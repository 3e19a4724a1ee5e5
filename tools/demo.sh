#!/usr/bin/env bash
# `make demo`: both protocols on the embedded scenarios. First the open-loop default: the
# held-out dataset on first use (data/default), the RSU and the vehicle as two processes over DDS
# through the channel shim with the shipped checkpoint (runs/default-<timestamp>/). Then closed
# loop: 10 held-out hidden-hazard worlds driven by the world, RSU and vehicle processes
# (scenarios/closed-loop.yaml; runs/closed-loop-<timestamp>/), where a late or lost RSU frame
# would change what the car does.
set -euo pipefail
build=${1:-build}
cd "$(dirname "$0")/.."
if [ ! -f models/seal-base.pt ]; then
  echo "demo: models/seal-base.pt is missing (see docs/model.md for how it is trained)" >&2
  exit 1
fi
"$build/bin/seal-launch" scenarios/default.yaml
"$build/bin/seal-launch" scenarios/closed-loop.yaml --set closed_loop.episodes=10
