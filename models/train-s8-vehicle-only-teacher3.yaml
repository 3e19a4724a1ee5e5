# Session 8, seed 3: "w/o infrastructure images" for train-s8-base-teacher3.yaml (same data,
# data/s8-train with hazard twins; same objective, hazard head included).
seed: 3
threads: 1
device: auto
out_dir: runs/s8-vonly-t3
data:
  train: [data/s8-train]
stages:
  - name: teacher_noinfra
    preset: teacher
    epochs: 3
    batch_size: 32
    lr: 5.0e-4
    semantic_weight: 10
    hazard_weight: 10
    ablations: {infrastructure: false}
