# Session 17 (seed 7, the replication in models/session17-replication.mk): the like-for-like control of train-s17-bigoracle-seed7.yaml: vehicle only,
# 2 epochs from the same cell stage (train-s16-bigcells-seed7.yaml), as train-s15-fcvonly.yaml.
seed: 7
threads: 1
device: auto
out_dir: runs/s17-bigvonly-seed7
data:
  train: [data/s10-train]
stages:
  - name: teacher_noinfra
    preset: teacher
    epochs: 2
    batch_size: 32
    lr: 3.0e-4
    init_from: runs/s16-bigcells-seed7/cells.pt
    ablations: {infrastructure: false}
