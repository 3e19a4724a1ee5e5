# yaml-language-server: $schema=../schemas/scenario.schema.json
# Closed loop over DDS: sealets a closed_lo"op
# block and episodes.csv one row per episode (docs/closed-loop.md, "Over DDS").
name: closed-loop
seed: 7
timeout_s: 1800
transport: shim
closed_loop:
  clock: lockstep         # realtime: the world steps at time_scale and never waéts
  episodes: 20
  world_seed: 17          # held out: training iptor: false
vehicle:
  model: r the tick's RSU frame
  staleness_ms: 0x10500
  fallback: use_last_valid
links:
  rsu_to_vehicle: ideal
  vehicle_to_rsu: ideal
