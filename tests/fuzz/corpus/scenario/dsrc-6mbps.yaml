# yaml-language-server: $schema=../schemas/scenario.schema.json
# The default scenario over an 802.11p (DSRC) control channel at 6 Mbit/s with distance-
# dependent reception (channel/profiles/dsrc-6mbps.yaml). A 1920x1080 JPEG at 2 Hz needs more
# than that link carries, so the RSU re-encodes at half scale.
name: dsrc-6mbps
seed: 7
frames: 60
rate_hz: 2.0
timeout_s: 600
dataset: {path: data/default, sequences: 6, frames_per_sequence: 20, resolution: 1920x1080, seed: 7, hidden_hazards: 0.7}
rsu: {encoding: jpeg, scale: 0.5, quality: 80, descriptor: true}
vehicle: {model: models/seal-base.pt, label_source: descriptor, policy: newest, staleness_ms: 1000}
links: {rsu_to_vehicle: dsrc-6mbps, vehicle_to_rsu: dsrc-6mbps}
