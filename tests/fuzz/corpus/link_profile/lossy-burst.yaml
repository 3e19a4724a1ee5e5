# yaml-language-server: $schema=../../schemas/link-profile.schema.json
# lossy-burst: a bursty-loss stress profile (Gilbert-Elliott, netem "loss gemodel" semantics).
# p = 1% (good -> bad), r = 25% (bad -> good, mean burst 4 datagrams), loss in bad 70%
# (1 - h), loss in good 0.1% (1 - k). Stationary loss = pi_good x (1 - k) + pi_bad x (1 - h)
#   = pi_good x 0.001 + pi_bad x 0.7 with pi_bad = 0.01 / 0.26 = 3.85%: 2.79% overall.
# 20 ms +- 5 ms normal delay. Parameters are chosen for testing robustness, not measured.
name: lossy-burst
description: Gilbert-Elliott bursty loss (mean 2.8%, bursts of ~4), 20 ms normal delay.
sources:
  - "Model: E. N. Gilbert (1960), E. O. Elliott (1963); parameterisation as in Linux tc-netem(8) 'loss gemodel p r 1-h 1-k'."
  - "Values are this project's synthetic stress parameters (not a measurement)."
rate:
  rate_bps: 10.0e6
  queue_bytes: 1500000   # 1000 x 1500-B frames (txqueuelen 1000); no mtu here, so loss draws stay per datagram
delay:
  delay_ms: 20.0
  jitter_ms: 5.0
  distribution: normal
loss:
  model: gilbert_elliott
  p: 0.01
  r: 0.25
  loss_bad: 0.7
  loss_good: 0.001
