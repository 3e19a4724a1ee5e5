# yaml-language-server: $schema=../../schemas/closed-loop.schema.json
# 200 held-out worlds that all have the hidden hazard vehicle (from the ego's right, behind a
# parked truck, seen early by the RSU camera), and that vehicle does not yield to the ego.
# The planner without the RSU view, with the safety layer on its own camera, and with the
# safety layer on its camera and the RSU's object list; the expert is the reference.
name: non-yielding-hazards
clock: lockstep
episodes: 200
world_seed: 17
hidden_hazards: 1.0
hazard_present: true
hazard_reacts: false
duration_s: 20
warmup_s: 2.5
plan_hz: 2
camera: 640x360
camera_seed: 1
model: models/seal-base.pt
threads: 1
arms: [vehicle-only, vehicle-only-safety, objects-safety, expert]
bootstrap: 2000
out_dir: runs/cooperative-safety/non-yielding-hazards
