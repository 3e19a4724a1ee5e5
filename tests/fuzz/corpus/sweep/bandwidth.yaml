# yaml-language-server: $schema=../schemas/sweep.schema.json
# bandwidth: how planning degrades as the RSU->vehicle link narrows. The default scenario
# (scenarios/default.yaml: generated 1920x1080 dataset data/default with normal, snow and fog
# sequences, the shipped checkpoint, the RSU sending its stored JPEGs at 2 Hz, 60 ticks) with
# the RSU->vehicle link capped at each rate. Weathers come out of each run's by_weather figures.
# The link template is a plain IP link: 28 B UDP/IPv4 per 1472-B frame and a drop-tail queue
# of 1.5 MB of wire bytes (Linux txqueuelen 1000 x 1500-B frames), no loss or delay, so the cap
# is the only impairment. (Equivalent to queue_packets: 1000, which counts link frames.)
#   build/bin/seal-sweep sweeps/bandwidth.yaml      (output: sweeps/bandwidth/)
name: bandwidth
description: L2 / collision / delivered rate / freshness vs RSU->vehicle link cap (0.5 to 100 Mbit/s), stored 1920x1080 JPEGs at 2 Hz, normal + snow + fog.
scenario: ../scenarios/default.yaml
set:
  frames: 60
  time_scale: 1.0
link:
  rate: {overhead_bytes: 28, mtu_bytes: 1472, queue_bytes: 1500000}
axes:
  bandwidth_mbps: [0.5, 1, 2, 6, 12, 27, 100]
