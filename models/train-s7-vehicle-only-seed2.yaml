# Student seed 2 of the student in train-s7-vehicle-only.yaml, from the same teacher (run
# train-s7-vehicle-only.yaml first). Pairs with train-s7-base-seed2.yaml.
seed: 2
threads: 1
device: auto
out_dir: runs/s7-vonly-seed2
data:
  train: [data/s6-train]
stages:
  - name: student_noinfra
    preset: base
    epochs: 8
    batch_size: 32
    lr: 1.0e-3
    hazard_weight: 10
    encoder_from: runs/s7-vonly/teacher_noinfra.pt
    freeze_encoder: true
    distill_from: runs/s7-vonly/teacher_noinfra.pt
    ablations: {infrastructure: false}
