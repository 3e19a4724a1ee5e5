# agents tools: seal-rsu, seal-vehicle, seal-launch (issue 7).
