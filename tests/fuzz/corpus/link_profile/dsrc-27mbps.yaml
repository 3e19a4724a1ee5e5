# yaml-language-server: $schema=../../schemas/link-profile.schema.json
# dsrc-27mbps: IEEE 802.11p on a 10 MHz channel at its top rate, 27 Mbit/s (64-QAM 3/4).
# Same MAC/PHY timing as dsrc-6mbps; the 247.5 us of per-frame PHY/MAC time is worth
# 247.5 us x 27 Mbit/s / 8 = 835 B, plus 66 B of headers = 901 B per frame.
# PRR uses the dsrc-6mbps link budget with S = -68 dBm (802.11 minimum sensitivity for
# 27 Mb/s at 10 MHz), so the range shrinks to about 150 m.
name: dsrc-27mbps
description: 802.11p 10 MHz service channel at 27 Mbit/s (64-QAM 3/4), short range.
sources:
  - "IEEE Std 802.11-2016, clause 17 (OFDM PHY, 10 MHz: 27 Mb/s = 64-QAM 3/4, -68 dBm minimum sensitivity) and OCB EDCA parameters."
  - "L. Cheng et al., IEEE JSAC 25(8), 2007 (dual-slope path loss, as in dsrc-6mbps)."
  - "3GPP TR 37.885 V15.3.0: 23 dBm UE power, 3 dBi vehicle antennas."
  - "Delay 2 ms and the 1000-datagram queue are this project's assumptions (as dsrc-6mbps)."
rate:
  rate_bps: 27.0e6
  overhead_bytes: 901
  mtu_bytes: 1472
  queue_packets: 1000
delay:
  delay_ms: 2.0
  jitter_ms: 0.5
  distribution: uniform
prr:
  - [10, 1.0]
  - [50, 1.0]
  - [100, 0.997]
  - [150, 0.54]
  - [200, 0.164]
  - [250, 0.035]
  - [300, 0.006]
  - [350, 0.001]
  - [400, 0.0]
