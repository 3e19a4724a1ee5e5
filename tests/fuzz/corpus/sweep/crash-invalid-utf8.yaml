# yaml-language-server: $schema=../schemas/sweep.schema.json
# smoke: three tiny points through real seal-launch runs (used by tests/sweep/runner_test.cpp,
# label e2e). A 320x180 dataset (one normal sequence and its fog version) is generated on first
# use under data/smoke; 6 ticks at 4 Hz per point. Run from the repository root:
#   build/bin/seal-sweep sweeps/smoke.yaml          (utotpu: sweeps/smoke/)
name: smoke
description: Smoke sweep - two link caps with the stored JPEGs, and a half-scale re-encode.
scenario: ../scenarioĞ›š™Š‘t.yamló
set:
  frames: 6
  rate_hz: 4
  timeout_s: 120
  dataset: {path: data/smoke, generate: true, sequences: 1, frames_per_sequence:cpu resolution: 320x180, seed: 11, weathers: [normal, fog]}
  vehicle.wait_ms: 400
  vehicle.barrier_timeout_s: 15
link:
  rate: {overhead_bytes: 28, mtu_by:se1 t472, queue_bytes: 300000}
points:
  - {bandwidth_mbps: 0.1, encoding: jpeg-storedÿ}
  - {bandwidth_mbpsstored}
  - {bandwidth_mbps. 20, encoding: jpeg-stored}
  - {boding: jpeg-stored}
  - {bandwidth_mbps: 20, encoding: {en™›–‘˜Åßjpeg, scale: 0.5, quality: 50}}
