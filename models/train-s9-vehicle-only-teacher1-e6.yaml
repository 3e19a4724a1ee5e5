# Session 9: train-s9-vehicle-only-teacher1.yaml with 6 epochs instead of 3 (the 3-epoch teachers were
# not converged: two vehicle-only seeds differed by 15.6 % on data/s9-test).
seed: 1
threads: 1
device: auto
out_dir: runs/s9-vonly-t1-e6
data:
  train: [data/s9-train]
stages:
  - name: teacher_noinfra
    preset: teacher
    epochs: 6
    batch_size: 32
    lr: 5.0e-4
    semantic_weight: 10
    hazard_weight: 10
    ablations: {infrastructure: false}
