# Student seed 3 (init, shuffling, infrastructure-dropout draws) of the student in
# train-s7-base.yaml, from the same teacher (run train-s7-base.yaml first). Pairs with
# train-s7-vehicle-only-seed3.yaml.
seed: 3
threads: 1
device: auto
out_dir: runs/s7-base-seed3
data:
  train: [data/s6-train]
stages:
  - name: student
    preset: base
    epochs: 8
    batch_size: 32
    lr: 1.0e-3
    infra_dropout: 0.15
    hazard_weight: 10
    encoder_from: runs/s7-base/teacher.pt
    freeze_encoder: true
    distill_from: runs/s7-base/teacher.pt
