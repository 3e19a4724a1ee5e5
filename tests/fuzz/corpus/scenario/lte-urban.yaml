# yaml-language-server: $schema=../schemas/scenario.schema.json
# Infrastructure data relayed over an urban LTE Uu uplink (gamma-distributed delay,
# channel/profiles/lte-uu-urban.yaml): frames arrive late, so the vehicle uses the newest one
# within a 1 s staleness budget.
name: lte-urban
seed: 7
frames: 60
rate_hz: 2.0
timeout_s: 600
dataset: {path: data/default, sequences: 6, frames_per_sequence: 20, resolution: 1920x1080, seed: 7, hidden_hazards: 0.7}
rsu: {encoding: jpeg-stored, descriptor: true}
vehicle: {model: models/seal-base.pt, label_source: descriptor, policy: newest, staleness_ms: 1000}
links: {rsu_to_vehicle: lte-uu-urban, vehicle_to_rsu: lte-uu-urban}
