# yaml-language-server: $schema=../schemas/scenario.schema.json
# Bursty Gilbert-Elliott loss on the RSU link (channel/profiles/lossy-burst.yaml): whole frames
# disappear in bursts; the vehicle waits briefly, then plans with the newest fresh frame or alone.
name: lossy-burst
seed: 7
frames: 60
rate_hz: 2.0
timeout_s: 600
dataset: {path: data/default, sequences: 6, frames_per_sequence: 20, resolution: 1920x1080, seed: 7, hidden_hazards: 0.7}
rsu: {encoding: jpeg-stored, descriptor: true}
vehicle: {model: models/seal-base.pt, label_source: descriptor, policy: wait, wait_ms: 200, staleness_ms: 600}
links: {rsu_to_vehicle: lossy-burst, vehicle_to_rsu: ideal}
