# yaml-language-server: $schema=../schemas/sweep.schema.json
# closed-loop-objects-caps: the RSU's object lists alone, or beside its camera on the same capped
# link. scenarios/cooperative-safety.yaml (pedestrians stepping out from behind parked vehicles,
# the safety layer on the vehicle camera and the RSU's CooperativePerception lists, realtime 4x),
# the RSU->vehicle link capped at 0.5, 1, 2 and 100 Mbit/s (scenario time) with the
# closed-loop-bandwidth.yaml template (1472-byte frames, 1.5 MB drop-tail queue). Encoding
# "objects": the lists alone (about 16 kbit/s). "jpeg+objects": the 640x360 RSU camera as JPEG q90
# (about 84 kB a frame, 1.3 Mbit/s at 2 Hz) on the same link, and the planner with the RSU view;
# where the cap is below the camera's rate the queue fills and the lists wait behind the frames.
# 100 episodes per point (8 points): 65 min of runs on the 2-core machine, 24 min with -j3.
name: closed-loop-objects-caps
description: Closed-loop collision rate vs the RSU->vehicle link cap (realtime 4x) with the RSU's object lists alone or beside its JPEG camera on the same link, pedestrians stepping out from behind parked vehicles, the safety layer on the vehicle camera and the RSU's objects.
scenario: ../scenarios/cooperative-safety.yaml
set:
  closed_loop.episodes: 100
link:
  rate: {overhead_bytes: 28, mtu_bytes: 1472, queue_bytes: 1500000}
axes:
  encoding:
    - {encoding: none, objects: true, label: objects}
    - {encoding: jpeg, quality: 90, objects: true, label: jpeg+objects}
  bandwidth_mbps: [0.5, 1, 2, 100]
