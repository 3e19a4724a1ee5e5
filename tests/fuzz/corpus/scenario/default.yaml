# yaml-language-server: $schema=../schemas/scenario.schema.json
# The embedded default (`make demo`): a generated held-out dataset with normal, snow and fog
# sequences, the shipped SEAL checkpoint, the RSU sending its stored 1920x1080 JPEGs over an
# ideal link through the channel shim. Paths are relative to the directory seal-launch runs in
# (the repository root for `make demo`).
name: default
seed: 7
frames: 60            # planning ticks, spread evenly over all samples (0 = all)
rate_hz: 2.0          # ticks per scenario second (the paper's f = 2 Hz)
time_scale: 1.0
timeout_s: 600
transport: shim
dataset:
  path: data/default
  generate: true
  sequences: 6
  frames_per_sequence: 20
  resolution: 1920x1080
  seed: 7             # training data uses seed 301: this set is held out
  hidden_hazards: 0.7 # as the shipped checkpoint's training data (seal-gen --hidden-hazards)
  weathers: [normal, snow, fog]
rsu:
  encoding: jpeg-stored
  descriptor: true
vehicle:
  model: models/seal-base.pt
  device: auto
  threads: 1
  label_source: descriptor
  policy: wait
  staleness_ms: 500
  wait_ms: 300
  fallback: use_last_valid
links:
  rsu_to_vehicle: ideal
  vehicle_to_rsu: ideal
