# yaml-language-server: $schema=../schemas/sweep.schema.json
# smoke: three tiny points through real seal-launch runs (used by tests/sweep/runner_test.cpp,
# label e2e). A 320x180 dataset (one normal sequence and its fog version) is generated on first
# use under data/smoke; 6 ticks at 4 Hz per point. Run from the repository root:
#   build/bin/seal-sweep sweeps/smoke.yaml          (output: sweeps/smoke/)
name: smoke
description: Smoke sweep - two link caps with the stored JPEGs, and a half-scale re-encode.
scenario: ../scenarios/default.yaml
set:
  frames: 6
  rate_hz: 4
  timeout_s: 120
  dataset: {path: data/smoke, generate: true, sequences: 1, frames_per_sequence: 6, resolution: 320x180, seed: 11, weathers: [normal, fog]}
  vehicle.wait_ms: 400
  vehicle.barrier_timeout_s: 15
link:
  rate: {overhead_bytes: 28, mtu_bytes: 1472, queue_bytes: 300000}
points:
  - {bandwidth_mbps: 0.1, encoding: jpeg-stored}
  - {bandwidth_mbps: 20, encoding: jpeg-stored}
  - {bandwidth_mbps: 20, encoding: {encoding: jpeg, scale: 0.5, quality: 50}}
