# Session 7, seed 3: "w/o infrastructure images" for train-s7-base-teacher3.yaml (the teacher
# stage of train-s6-vehicle-only.yaml on data/s7-train, same auxiliary hazard target, which the
# vehicle view alone cannot decide on unseen worlds).
seed: 3
threads: 1
device: auto
out_dir: runs/s7-vonly-t3
data:
  train: [data/s7-train]
stages:
  - name: teacher_noinfra
    preset: teacher
    epochs: 3
    batch_size: 32
    lr: 5.0e-4
    semantic_weight: 10
    hazard_weight: 10
    ablations: {infrastructure: false}
