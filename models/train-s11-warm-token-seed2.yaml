# Session 11, warm start, with-view arm with the hazard token (seed 2): train-s11-warm-view-seed2.yaml plus
# hazard_token: true, so the RSU hazard-cell head is part of the model and its map reaches the
# fusion encoder as one token. Same start and schedule as train-s11-warm-vonly-seed2.yaml.
seed: 2
threads: 1
device: auto
out_dir: runs/s11-warm-token-seed2
data:
  train: [data/s10-train]
stages:
  - name: teacher
    preset: teacher
    epochs: 2
    batch_size: 32
    lr: 3.0e-4
    infra_dropout: 0.15
    semantic_weight: 10      # now on both views
    hazard_weight: 10
    hazard_cell_weight: 50   # per RSU token: is the hidden road user the ego will yield to in this cell
    hazard_token: true       # the hazard-cell map as a fusion token (config.hpp); the cell head is the model's own
    init_from: runs/s11-warm-stage1-seed2/teacher_noinfra_epoch004.pt
