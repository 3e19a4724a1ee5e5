# Session 16: seed 6 of train-s15-fcvonly.yaml, the like-for-like control of
# train-s15-fcoracle-seed6.yaml: vehicle only, 2 epochs from the same frozen-context cell stage.
seed: 6
threads: 1
device: auto
out_dir: runs/s15-fcvonly-seed6
data:
  train: [data/s10-train]
stages:
  - name: teacher_noinfra
    preset: teacher
    epochs: 2
    batch_size: 32
    lr: 3.0e-4
    init_from: runs/s15-fcells-seed6/cells.pt
    ablations: {infrastructure: false}
