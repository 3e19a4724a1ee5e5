# Session 15 (seed 3): train-s14-ctxoracle-seed3.yaml with one change: the oracle map the hazard
# token reads in training is all 0 for 30 % of the samples (hazard_map_dropout), so the planner
# also learns the vehicle-side cues for the hidden hazards its head will miss.
seed: 3
threads: 1
device: auto
out_dir: runs/s15-mapdrop-seed3
data:
  train: [data/s10-train]
  val: [data/s12-val]
stages:
  - name: teacher
    preset: teacher
    epochs: 2
    batch_size: 32
    lr: 3.0e-4
    infra_dropout: 0.15
    hazard_cell_weight: 5
    hazard_token: true
    hazard_context: true
    oracle_hazard_map: true
    hazard_map_dropout: 0.3   # the oracle map set to all 0 in 30 % of the training samples
    init_from: runs/s14-ctxcells-seed3/cells.pt
