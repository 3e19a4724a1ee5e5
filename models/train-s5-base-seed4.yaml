# Student seed 4 (init, shuffling, infrastructure-dropout draws) of the student in
# train-s5-base.yaml, from the same teacher (run train-s5-base.yaml first). Pairs with
# train-s5-vehicle-only-seed4.yaml for the "w/o infrastructure images" comparison.
seed: 4
threads: 1
device: auto
out_dir: runs/s5b-base-seed4
data:
  train: [data/s5b-train]
stages:
  - name: student
    preset: base
    epochs: 8
    batch_size: 32
    lr: 1.0e-3
    infra_dropout: 0.15
    encoder_from: runs/s5b-base/teacher.pt
    freeze_encoder: true
    distill_from: runs/s5b-base/teacher.pt
