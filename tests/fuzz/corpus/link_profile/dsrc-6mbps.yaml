# yaml-language-server: $schema=../../schemas/link-profile.schema.json
# dsrc-6mbps: IEEE 802.11p (ITS-G5 / DSRC) on a 10 MHz channel at 6 Mbit/s (QPSK 1/2), the
# rate SAE J2945/1 uses for basic safety messages on the control channel.
#
# Per-frame overhead (bytes of air time at 6 Mbit/s), from the 802.11 OFDM PHY/MAC at 10 MHz:
#   UDP 8 + IPv4 20 + 802.11 QoS MAC header 26 + LLC/SNAP 8 + FCS 4          =  66 B
#   PHY preamble 32 us + SIGNAL 8 us + AIFS(AC_BE) 32 + 6 x 13 us + mean backoff
#   CWmin/2 x slot = 7.5 x 13 us: 40 + 110 + 97.5 = 247.5 us x 6 Mbit/s / 8  = 186 B
#   total 252 B per frame; frames carry at most 1472 B of UDP payload (IP MTU 1500).
# Agents should set ShimConfig::udp.max_message_bytes <= 1472 on this link: a larger RTPS
# datagram is IP-fragmented and lost when any of its frames is lost.
# PRR(d) = Phi((P_tx + G_tx + G_rx - S - PL(d)) / sigma(d)) with P_tx 23 dBm, 3 dBi antennas,
# S = -82 dBm (802.11 minimum sensitivity, 6 Mb/s at 10 MHz), dual-slope path loss
# PL(d) = 47.86 + 21 log10(d) (d <= 100 m, sigma 2.6 dB), 89.86 + 38 log10(d/100) beyond
# (sigma 4.4 dB), free space at 1 m for 5.9 GHz as the intercept.
name: dsrc-6mbps
description: 802.11p 10 MHz control channel, 6 Mbit/s, 2 ms access + propagation, PRR by distance.
sources:
  - "IEEE Std 802.11-2016, clause 17 (OFDM PHY, 10 MHz channel spacing: 13 us slot, 32 us SIFS, 32 us preamble, -82 dBm minimum sensitivity at 6 Mb/s) and EDCA parameters for OCB (AC_BE AIFSN 6, CWmin 15)."
  - "SAE J2945/1 (2016): 6 Mbit/s on the safety channel."
  - "L. Cheng, B. Henty, D. Stancil, F. Bai, P. Mudalige, 'Mobile vehicle-to-vehicle narrow-band channel measurement and characterization of the 5.9 GHz DSRC frequency band', IEEE JSAC 25(8), 2007: dual-slope path loss, exponents 2.1 / 3.8, 100 m breakpoint, sigma 2.6 / 4.4 dB."
  - "3GPP TR 37.885 V15.3.0 (V2X evaluation methodology): 23 dBm UE power, 3 dBi vehicle antennas."
  - "Delay 2 ms (mean channel access + propagation at light load) and queue of 1000 datagrams (Linux default txqueuelen) are this project's assumptions."
rate:
  rate_bps: 6.0e6
  overhead_bytes: 252
  mtu_bytes: 1472
  queue_packets: 1000
delay:
  delay_ms: 2.0
  jitter_ms: 0.5
  distribution: uniform
prr:
  - [10, 1.0]
  - [100, 1.0]
  - [150, 0.999]
  - [200, 0.986]
  - [250, 0.914]
  - [300, 0.753]
  - [350, 0.542]
  - [400, 0.346]
  - [450, 0.201]
  - [500, 0.109]
  - [600, 0.028]
  - [700, 0.006]
  - [800, 0.001]
  - [900, 0.0]
