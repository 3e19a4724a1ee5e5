# yaml-language-server: $schema=../../../schemas/weather-preset.schema.json
# Heavy snow as in the paper's snow prompt: falling flakes of varying size (denser at distance),
# accumulation on horizontal surfaces and object tops, partly covered road and markings with tyre
# tracks, high-albedo brightness / contrast change, blue shadows, flurries hiding distant objects,
# snow on the lens housing, glare at light sources.
# Fields: seal/scenarios/snow.hpp. [lo, hi] = drawn uniformly once per frame (shared by both views).
name: snow-heavy
weather: snow
params:
  flake_count_per_mpx: [4000, 6000]
  flake_diameter_min_m: 0.003
  flake_diameter_max_m: 0.012
  flake_near_m: 0.3
  flake_far_m: 15
  fall_speed_mps: 1.5
  exposure_s: [0.008, 0.015]
  wind_angle_deg: [-20, 20]
  flake_opacity: 0.85
  flake_rgb: [0.92, 0.94, 0.98]
  defocus_px_at_1m: 3
  accumulation: 0.9
  horizontal_cos: 0.8
  vertical_coverage: 0.08
  road_coverage: [0.45, 0.65]
  marking_coverage: 0.65
  coverage_patchiness: 0.7
  coverage_patch_m: 2.0                # ground patches [m]
  coverage_noise_cells: 24            # off the ground, across the width
  cap_thickness_m: 0.1
  tyre_track_lanes: 3
  tyre_track_lane_width_m: 3.5
  tyre_track_gauge_m: 1.6
  tyre_track_width_m: 0.35
  tyre_track_offset_m: 0
  tyre_track_clearing: 0.8
  albedo: 0.9
  snow_rgb: [0.92, 0.94, 1.0]
  shadow_tint_rgb: [0.78, 0.87, 1.12]
  shadow_threshold: 0.7
  brightness_gain: 1.1
  contrast_scale: 0.85
  snowfall_visibility_m: [150, 300]
  flurry_strength: 0.5
  flurry_cells: 5
  snowfall_airlight_rgb: [0.72, 0.75, 0.80]
  lens_snow_width_frac: 0.06
  lens_snow_opacity: 0.85
  lens_snow_cells: 10
  glare_threshold: 0.85
  glare_strength: 0.8
  glare_radius_frac: 0.01
  glare_streak_frac: 0.03
