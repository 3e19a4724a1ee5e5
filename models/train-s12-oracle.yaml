# Session 12, diagnostic (seed 1): what a correct RSU hazard map is worth to the planner. The
# hazard token reads the hazard-cell targets instead of the model's cell head (oracle_hazard_map,
# trainer.hpp), in training and in the validation L_gen; otherwise train-s11-warm-view-plain.yaml
# (2 epochs from the vehicle-only stage 1, no auxiliary targets). Compare its val_gen on
# data/s12-val with train-s12-token.yaml and train-s12-vonly.yaml, its training L_gen with the
# vehicle-only and plain-view arms of session 11 (train-s11-warm-{vonly,view}-plain.yaml); its model
# file has an untrained cell head: evaluate it with seal-eval --oracle-hazard-map (the same targets).
seed: 1
threads: 1
device: auto
out_dir: runs/s12-oracle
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
    hazard_token: true
    oracle_hazard_map: true
    init_from: runs/s11-warm-stage1/teacher_noinfra_epoch004.pt
