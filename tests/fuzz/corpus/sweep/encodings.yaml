# yaml-language-server: $schema=../schemas/sweep.schema.json
# encodings: which RSU encoding is worth its bits at a few link caps. The default scenario
# with each encoding (stored JPEG, re-encoded JPEG at half and quarter scale, half-scale PNG,
# frozen-encoder visual tokens fp16 / int8, the scene descriptor alone, and no RSU at all)
# crossed with three caps; the same link template as bandwidth.yaml.
#   build/bin/seal-sweep sweeps/encodings.yaml      (output: sweeps/encodings/)
name: encodings
description: RSU encodings x link caps (1, 6, 27 Mbit/s) - accuracy vs bits, best encoding per cap.
scenario: ../scenarios/default.yaml
set:
  frames: 60
link:
  rate: {overhead_bytes: 28, mtu_bytes: 1472, queue_bytes: 1500000}
axes:
  bandwidth_mbps: [1, 6, 27]
  encoding:
    - jpeg-stored
    - {encoding: jpeg, scale: 0.5, quality: 80}
    - {encoding: jpeg, scale: 0.25, quality: 70}
    - {encoding: png, scale: 0.5}
    - tokens-fp16
    - tokens-int8
    - descriptor-only
    - no-rsu
