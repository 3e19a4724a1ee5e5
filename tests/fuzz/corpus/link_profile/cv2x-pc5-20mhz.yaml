# yaml-language-server: $schema=../../schemas/link-profile.schema.json
# cv2x-pc5-20mhz: LTE-V2X sidelink (PC5, 3GPP Rel-14 mode 4) on a 20 MHz channel at 5.9 GHz.
# Capacity: 100 PRBs x 12 subcarriers x 9 data symbols per 1 ms subframe (14 symbols minus 4
# DMRS and 1 guard symbol) = 10800 resource elements; at 16-QAM with code rate ~0.5 that is
# 21.6 kbit per ms; after the PSCCH (2 PRBs per 10-PRB subchannel) about 20 Mbit/s.
# Delay: semi-persistent scheduling with a 20 ms resource reservation interval, so a packet
# waits uniformly 0..20 ms for its reserved resource (mean 10 ms).
# Loss: PRR(d) from the dsrc-6mbps path-loss model with an SINR threshold of 8 dB over the
# noise floor (-174 dBm/Hz + 10 log10(18 MHz) + 9 dB noise figure = -92.4 dBm), i.e.
# S = -84.4 dBm; one blind HARQ retransmission (max_retries: 1).
# Per-frame overhead: UDP/IPv4 28 B + PDCP/RLC/MAC headers (~ 8 B) = 36 B; transport blocks of
# up to 1472 B of UDP payload are assumed.
name: cv2x-pc5-20mhz
description: LTE-V2X PC5 sidelink mode 4, 20 MHz, ~20 Mbit/s, SPS 20 ms, PRR by distance, 1 HARQ retx.
sources:
  - "3GPP TS 36.211 V14 (sidelink: 4 DMRS symbols per subframe for V2X, last symbol as guard) and TS 36.213 V14 (sidelink MCS, mode 4 semi-persistent scheduling, one blind retransmission)."
  - "3GPP TS 36.321 V14 (resource reservation intervals 20/50/100 ms) ."
  - "L. Cheng et al., IEEE JSAC 25(8), 2007 (path loss, as in dsrc-6mbps); 3GPP TR 37.885 V15.3.0 (23 dBm, 3 dBi, 9 dB noise figure)."
  - "The 8 dB SINR threshold for 16-QAM 1/2 and the 1000-datagram queue are this project's assumptions."
rate:
  rate_bps: 20.0e6
  overhead_bytes: 36
  mtu_bytes: 1472
  queue_packets: 1000
delay:
  delay_ms: 10.0
  jitter_ms: 10.0
  distribution: uniform
loss:
  model: none
  max_retries: 1
prr:
  - [10, 1.0]
  - [150, 1.0]
  - [200, 0.997]
  - [250, 0.972]
  - [300, 0.89]
  - [350, 0.742]
  - [400, 0.559]
  - [450, 0.385]
  - [500, 0.246]
  - [600, 0.085]
  - [700, 0.026]
  - [800, 0.007]
  - [900, 0.0]
