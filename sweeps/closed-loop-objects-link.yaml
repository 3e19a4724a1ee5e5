# yaml-language-server: $schema=../schemas/sweep.schema.json
# closed-loop-objects-link: what the RSU->vehicle link's delay and loss do to a car that brakes on
# the RSU's object lists. scenarios/cooperative-safety.yaml: held-out worlds each with a pedestrian
# stepping out from behind a parked vehicle, the RSU's CooperativePerception lists (about 1 kB,
# 2 Hz) through the shim, the vehicle-only planner under the safety layer on its camera and those
# lists; realtime clock at 4x, so delays are scenario time (the shim delays by delay_ms / 4 of
# wall time). Points: delays 0, 500, 1000 and 2000 ms, loss 0.5 and 0.9 per datagram (off the
# delay axis), and vehicle.safety: vehicle (the safety layer on the vehicle camera alone: no RSU
# objects, the reference line). The report gives each point's collision rate minus the first
# point's, paired over the same worlds.
# 100 episodes per point (7 points): 56 min of runs on the 2-core machine, 24 min with -j3.
name: closed-loop-objects-link
description: Closed-loop collision rate vs the RSU object lists' delay and loss over the shim (realtime 4x), pedestrians stepping out from behind parked vehicles, the safety layer on the vehicle camera and the RSU's objects; the vehicle camera alone as the reference.
scenario: ../scenarios/cooperative-safety.yaml
set:
  closed_loop.episodes: 100
points:
  - {delay_ms: 0}
  - {delay_ms: 500}
  - {delay_ms: 1000}
  - {delay_ms: 2000}
  - {loss: 0.5}
  - {loss: 0.9}
  - {vehicle.safety: vehicle}
