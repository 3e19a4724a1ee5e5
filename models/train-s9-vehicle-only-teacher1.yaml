# Session 9, seed 1: "w/o infrastructure images" for train-s9-base-teacher1.yaml (same data,
# data/s9-train with decisive hazard twins; same objective, hazard head included).
seed: 1
threads: 1
device: auto
out_dir: runs/s9-vonly-t1
data:
  train: [data/s9-train]
stages:
  - name: teacher_noinfra
    preset: teacher
    epochs: 3
    batch_size: 32
    lr: 5.0e-4
    semantic_weight: 10
    hazard_weight: 10
    ablations: {infrastructure: false}
