# yaml-language-server: $schema=../../../schemas/weather-preset.schema.json
# Moderate fog: visibility 80-150 m, same effects as fog-dense at lower strength.
# Fields: seal/scenarios/fog.hpp. [lo, hi] = drawn uniformly once per frame (shared by both views).
name: fog-moderate
weather: fog
params:
  visibility_m: [80, 150]
  density_noise: 0.1
  density_noise_cells: 5
  airlight_rgb: [0.70, 0.72, 0.76]
  brightening: 0.03
  saturation_scale: 0.9
  contrast_scale: 0.95
  tint_rgb: [0.98, 1.0, 1.02]
  halo_threshold: 0.8
  halo_strength: 1.0
  halo_radius_frac: 0.004
  volumetric_strength: 0.5
  volumetric_radius_frac: 0.03
  structure_min_transmission: 0.0
