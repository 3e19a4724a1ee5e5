# yaml-language-server: $schema=../schemas/scenario.schema.json
# The vehicle alone: no RSU process, no infrastructure view, the planner's learned "missing"
# embedding in its place. The scenario label comes from the model's own prediction.
name: no-infrastructure
seed: 7
frames: 60
rate_hz: 2.0
timeout_s: 600
dataset: {path: data/default, sequences: 6, frames_per_sequence: 20, resolution: 1920x1080, seed: 7, hidden_hazards: 0.7}
rsu: {enabled: false}
vehicle: {model: models/seal-base.pt, label_source: predicted, policy: vehicle-only}
links: {rsu_to_vehicle: ideal, vehicle_to_rsu: ideal}
