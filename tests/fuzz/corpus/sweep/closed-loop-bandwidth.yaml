# yaml-language-server: $schema=../schemas/sweep.schema.json
# closed-loop-bandwidth: closed-loop driving as the RSU->vehicle link narrows. The closed-loop
# scenario (scenarios/closed-loop.yaml: seal-world plays held-out hidden-hazard worlds, seal-vehicle
# plans with the shipped checkpoint, seal-rsu sends the rendered 640x360 RSU camera as JPEG q90,
# about 84 kB a frame, through the shim) with the RSU->vehicle link capped at each rate, the link
# template of bandwidth.yaml; beside the caps, on an uncapped link, 1 % loss per link frame, a
# 1000 ms delay, and vehicle.policy vehicle-only (the vehicle ignores the RSU: the no-V2X
# reference).
# Lockstep clock: the world waits for each plan, so a cap or a delay costs wall time, not scenario
# time, and the vehicle waits vehicle.wait_ms of wall time for the tick's RSU frame before it plans
# with an older one (no older than staleness_ms, 500 ms of scenario time) or none. This sweep sets
# wait_ms to 500, one planning period at 2 Hz, so a frame the link cannot carry within a period is
# late as it would be in real time; with the scenario's 2000 ms every cap down to 0.5 Mbit/s
# would deliver every frame in time (84 kB take 1.4 s at 0.5 Mbit/s) and only slow the run.
# 20 episodes per point: about 25 min on the 2-core machine, estimated from a run with
# --set closed_loop.episodes=6 that took 8 min 15 s (0.5 and 1 Mbit/s 1 min 40 s each, every tick
# waiting out wait_ms; 100 Mbit/s 11 s). More episodes:
#   build/bin/seal-sweep sweeps/closed-loop-bandwidth.yaml --set closed_loop.episodes=200
#   (or edit closed_loop.episodes below; output: sweeps/closed-loop-bandwidth/)
name: closed-loop-bandwidth
description: Closed-loop collision rate / score / RSU frames used vs RSU->vehicle link cap (0.5 to 100 Mbit/s), plus 1 % loss, 1000 ms delay and vehicle-only, hidden-hazard worlds, lockstep.
scenario: ../scenarios/closed-loop.yaml
set:
  closed_loop.episodes: 20
  closed_loop.camera: 640x360
  vehicle.wait_ms: 500
link:
  rate: {overhead_bytes: 28, mtu_bytes: 1472, queue_bytes: 1500000}
points:
  - {bandwidth_mbps: 0.5}
  - {bandwidth_mbps: 1}
  - {bandwidth_mbps: 2}
  - {bandwidth_mbps: 6}
  - {bandwidth_mbps: 12}
  - {bandwidth_mbps: 27}
  - {bandwidth_mbps: 100}
  - {loss: 0.01}
  - {delay_ms: 1000}
  - {vehicle.policy: vehicle-only}
