# yaml-language-server: $schema=../../schemas/closed-loop.schema.json
# The held-out closed-loop evaluation: 200 worlds that all have a hidden hazard (a vehicle from
# the ego's right behind a parked truck that only the RSU camera sees; in half of them it is
# there), driven by the shipped planner with and without the RSU view, constant velocity and
# the privileged expert. World seed 17 is not a training seed (training data: 301 and up).
name: hidden-hazards
clock: lockstep
episodes: 200
world_seed: 17
hidden_hazards: 1.0
hidden_only: true
duration_s: 20
warmup_s: 2.5
plan_hz: 2
camera: 640x360
camera_seed: 1
model: models/seal-base.pt
threads: 1
arms: [planner, vehicle-only, vehicle-only-safety, objects-safety, cooperative-safety, constant-velocity, expert]
bootstrap: 2000
out_dir: runs/closed-loop/hidden-hazards
