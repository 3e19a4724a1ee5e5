# yaml-language-server: $schema=../schemas/scenario.schema.json
# Closed loop over DDS: seal-world plays generated hidden-hazard worlds and drives the ego along
# the plans of seal-vehicle (the shipped checkpoint), which receives the RSU camera from
# seal-rsu as JPEG through the channel shim. Three processes; results.json gets a closed_loop
# block and episodes.csv one row per episode (docs/closed-loop.md, "Over DDS").
name: closed-loop
seed: 7
timeout_s: 1800
transport: shim
closed_loop:
  clock: lockstep         # realtime: the world steps at time_scale and never waits
  episodes: 20
  world_seed: 17          # held out: training data uses 301
  hidden_hazards: 1.0
  hidden_only: true
  duration_s: 20
  plan_hz: 2
  camera: 640x360
  plan_timeout_s: 30
rsu:
  encoding: jpeg
  quality: 90
  descriptor: false
vehicle:
  model: models/seal-base.pt
  device: cpu
  threads: 1
  policy: wait
  wait_ms: 2000           # lockstep: how long the vehicle waits (wall time) for the tick's RSU frame
  staleness_ms: 500
  fallback: use_last_valid
links:
  rsu_to_vehicle: ideal
  vehicle_to_rsu: ideal
