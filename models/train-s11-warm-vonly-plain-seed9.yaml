# Session 17 (replication, models/session17-replication.mk): seed 9 of train-s11-warm-vonly-plain.yaml (vehicle only, 2 epochs from the shared
# stage 1 without the auxiliary targets), the best vehicle-only recipe.
seed: 9
threads: 1
device: auto
out_dir: runs/s11-warm-vonly-plain-seed9
data:
  train: [data/s10-train]
stages:
  - name: teacher_noinfra
    preset: teacher
    epochs: 2
    batch_size: 32
    lr: 3.0e-4
    init_from: runs/s11-warm-stage1-seed9/teacher_noinfra_epoch004.pt
    ablations: {infrastructure: false}
