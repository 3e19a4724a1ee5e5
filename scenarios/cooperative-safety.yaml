# yaml-language-server: $schema=../schemas/scenario.schema.json
# Cooperative safety over DDS, where the RSU decides: seal-world plays held-out worlds in which a
# pedestrian steps out from behind a parked vehicle on the ego's approach (jaywalkers: true),
# seal-rsu sends its object list (a CooperativePerception message per planning tick, about 1 kB)
# through the channel shim, and seal-vehicle plans without the RSU view (the shipped checkpoint)
# under the safety layer on its own camera's road users and the RSU's objects.
# Realtime clock at 4x: the link's delay, loss and cap act in scenario time (seal-sweep scales
# them by time_scale), so a list the link holds up is old when it is used; a list up to 3 s old is
# still used, its objects moved on to the planning time at their speed. The vehicle waits up to
# 25 ms of wall time (100 ms of scenario time) for the tick's list, then plans with the newest one.
# Sweeps of the link: sweeps/closed-loop-objects-link.yaml, sweeps/closed-loop-objects-caps.yaml.
name: cooperative-safety
seed: 7
time_scale: 4
timeout_s: 3600
transport: shim
closed_loop:
  clock: realtime
  episodes: 20
  world_seed: 17          # held out: training data uses 301
  hidden_hazards: 0.0
  jaywalkers: true
  duration_s: 20
  plan_hz: 2
  camera: 640x360
rsu:
  encoding: none          # the object list alone (jpeg: the camera beside it, on the same link)
  objects: true
vehicle:
  model: models/seal-base.pt
  device: cpu
  threads: 1
  policy: wait
  wait_ms: 25
  staleness_ms: 3000
  fallback: use_last_valid
  safety: cooperative
links:
  rsu_to_vehicle: ideal
  vehicle_to_rsu: ideal
