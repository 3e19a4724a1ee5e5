# Session 12, stage 3 of 3 (seed 1): the planner with the infrastructure view and the hazard
# token, warm-started from the encoder_only stage (train-s12-cells.yaml), whose text, fusion
# and decoder are the vehicle-only stage 1's. Same schedule as the vehicle-only arm
# train-s11-warm-vonly-plain.yaml (2 epochs, lr 3e-4, from the same stage 1); the cell
# head keeps its target so the map the token reads stays a hazard map.
seed: 1
threads: 1
device: auto
out_dir: runs/s12-token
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
    init_from: runs/s12-cells/cells.pt
