# yaml-language-server: $schema=../../schemas/link-profile.schema.json
# ideal: no impairment at all. Datagrams pass the shim unchanged and undelayed (the reference
# for overhead_ratio in seal-channel-bench and for runs without a network model).
name: ideal
description: Pass-through link (no rate limit, delay, loss or queue).
sources:
  - "Reference profile; no external numbers."
