# yaml-language-server: $schema=../../schemas/link-profile.schema.json
# lte-uu-urban: cellular uplink (LTE Uu) as configured in Eclipse MOSAIC's cell simulator
# example scenarios: 28 Mbit/s uplink capacity, GammaRandomDelay with 50 ms minimum and 150 ms
# expected delay, lossProbability 0 with maxRetries 2.
# MOSAIC draws Gamma(shape 2, scale 2) x (expDelay - minDelay) / 4 + minDelay, which is
# delay_ms + (expected_ms - delay_ms) x Gamma(2, 1) / 2 here (same distribution).
# MOSAIC has no FIFO (it rejects traffic beyond capacity); the 0.5 s queue (28e6 / 8 / 2 B)
# is this project's assumption so bursts of fragments are buffered like in an eNB.
name: lte-uu-urban
description: MOSAIC-like LTE uplink, 28 Mbit/s, gamma delay min 50 ms / mean 150 ms.
sources:
  - "Eclipse MOSAIC, bundle/src/assembly/resources/scenarios/Tiergarten/cell/network.json (globalNetwork.uplink: capacity 28000000, GammaRandomDelay minDelay 50 ms expDelay 150 ms, lossProbability 0.0, maxRetries 2)."
  - "Eclipse MOSAIC, lib/mosaic-communication .../model/delay/GammaRandomDelay.java (Gamma(2, 2) x 0.25 (exp - min) + min)."
  - "The 1.75 MB queue is this project's assumption."
rate:
  rate_bps: 28.0e6
  queue_bytes: 1750000
delay:
  distribution: gamma
  delay_ms: 50.0
  expected_ms: 150.0
loss:
  model: none
  max_retries: 2
