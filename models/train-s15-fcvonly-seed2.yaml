# Session 15 (seed 2): the like-for-like control of train-s15-fcoracle-seed2.yaml: vehicle only, 2
# epochs from the same frozen-context cell stage (as train-s14-ctxvonly-seed2.yaml from session 14's).
seed: 2
threads: 1
device: auto
out_dir: runs/s15-fcvonly-seed2
data:
  train: [data/s10-train]
stages:
  - name: teacher_noinfra
    preset: teacher
    epochs: 2
    batch_size: 32
    lr: 3.0e-4
    init_from: runs/s15-fcells-seed2/cells.pt
    ablations: {infrastructure: false}
