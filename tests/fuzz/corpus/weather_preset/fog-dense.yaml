# yaml-language-server: $schema=../../../schemas/weather-preset.schema.json
# Dense fog as in the paper's fog prompt: visibility about 30-50 m, density rising with distance,
# lower contrast and saturation, slightly cooler tones, uniform brightening from scattering,
# halos and light diffusion around bright sources; key objects keep a trace of structure.
# Fields: seal/scenarios/fog.hpp. [lo, hi] = drawn uniformly once per frame (shared by both views).
name: fog-dense
weather: fog
params:
  visibility_m: [30, 50]            # [m]; beta = 3.912 / visibility
  density_noise: 0.15               # relative beta modulation (patchy fog)
  density_noise_cells: 5            # noise cells across the width
  airlight_rgb: [0.66, 0.69, 0.74]  # linear RGB of the fog
  brightening: 0.05                 # uniform lift from forward scattering
  saturation_scale: 0.8
  contrast_scale: 0.9
  tint_rgb: [0.97, 1.0, 1.04]       # slightly cooler
  halo_threshold: 0.8               # display luminance of light sources
  halo_strength: 1.5
  halo_radius_frac: 0.004           # of image width
  volumetric_strength: 0.8
  volumetric_radius_frac: 0.03
  structure_min_transmission: 0.1   # key objects (semantic mask only)
