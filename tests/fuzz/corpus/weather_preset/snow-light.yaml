# yaml-language-server: $schema=../../../schemas/weather-preset.schema.json
# Light snow: fewer flakes, thin patchy cover, mostly clear road, distant objects still visible.
# Fields: seal/scenarios/snow.hpp. [lo, hi] = drawn uniformly once per frame (shared by both views).
name: snow-light
weather: snow
params:
  flake_count_per_mpx: [1000, 2000]
  flake_diameter_min_m: 0.002
  flake_diameter_max_m: 0.008
  flake_near_m: 0.3
  flake_far_m: 15
  fall_speed_mps: 1.0
  exposure_s: [0.008, 0.015]
  wind_angle_deg: [-10, 10]
  flake_opacity: 0.75
  flake_rgb: [0.92, 0.94, 0.98]
  defocus_px_at_1m: 3
  accumulation: 0.55
  horizontal_cos: 0.85
  vertical_coverage: 0.02
  road_coverage: [0.1, 0.2]
  marking_coverage: 0.2
  coverage_patchiness: 0.8
  coverage_patch_m: 1.5                # ground patches [m]
  coverage_noise_cells: 24            # off the ground, across the width
  cap_thickness_m: 0.04
  tyre_track_lanes: 3
  tyre_track_lane_width_m: 3.5
  tyre_track_gauge_m: 1.6
  tyre_track_width_m: 0.35
  tyre_track_offset_m: 0
  tyre_track_clearing: 0.9
  albedo: 0.88
  snow_rgb: [0.92, 0.94, 1.0]
  shadow_tint_rgb: [0.85, 0.92, 1.06]
  shadow_threshold: 0.7
  brightness_gain: 1.05
  contrast_scale: 0.93
  snowfall_visibility_m: [800, 1500]
  flurry_strength: 0.3
  flurry_cells: 5
  snowfall_airlight_rgb: [0.72, 0.75, 0.80]
  lens_snow_width_frac: 0.02
  lens_snow_opacity: 0.7
  lens_snow_cells: 10
  glare_threshold: 0.85
  glare_strength: 0.5
  glare_radius_frac: 0.008
  glare_streak_frac: 0.02
