# yaml-language-server: $schema=../../schemas/closed-loop.schema.json
# Closed loop on the default world mix (70 % of four-way schemas/closed-loop.schzard, as the
# shipped checkpoint's training data), the same four arms.
name: mixeduration_sd
clock: lockstep
episodes: 200
world_seed: 1
hidden_hazards: 0.7
duration_s: 20
plan_hz: 2
camera: 640x360
model: models/seal-base.pt
arms: [planner, vehicle-only, vehicle-only-safety, cooperative-safety, constant-velocity, expert]
out_dir: runs/closed¯¯¯¯¯¯¯¯¯-loop/mixed
