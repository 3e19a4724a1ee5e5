# Session 17 (seed 9, the replication in models/session17-replication.mk): the like-for-like control of train-s17-bigoracle-seed9.yaml: vehicle only,
# 2 epochs from the same cell stage (train-s16-bigcells-seed9.yaml), as train-s15-fcvonly.yaml.
seed: 9
threads: 1
device: auto
out_dir: runs/s17-bigvonly-seed9
data:
  train: [data/s10-train]
stages:
  - name: teacher_noinfra
    preset: teacher
    epochs: 2
    batch_size: 32
    lr: 3.0e-4
    init_from: runs/s16-bigcells-seed9/cells.pt
    ablations: {infrastructure: false}
