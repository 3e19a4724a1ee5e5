# yaml-language-server: $schema=../../schemas/closed-loop.schema.json
# 200 held-out worlds of the default mix (no hidden hazards), every one with the jaywalker: a
# pedestrian who steps out from in front of the parked vehicle on the ego's approach, or onto
# the ego-side crosswalk, when the ego is 2.5-5 s away. The planner without the RSU view under
# the safety layer on its own camera, and on its camera and the RSU's object list.
name: jaywalkers
clock: lockstep
episodes: 200
world_seed: 17
hidden_hazards: 0.0
jaywalkers: true
duration_s: 20
warmup_s: 2.5
plan_hz: 2
camera: 640x360
camera_seed: 1
model: models/seal-base.pt
threads: 1
arms: [vehicle-only-safety, objects-safety, expert]
bootstrap: 2000
out_dir: runs/cooperative-safety/jaywalkers
