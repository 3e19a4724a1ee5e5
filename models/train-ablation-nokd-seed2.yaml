# Second seed (student init, shuffling, dropout draws) of train-ablation-nokd.yaml, same frozen teacher encoder.
# The full base student (infrastructure view on) without distillation: the like-for-like twin
# of train-ablation-noinfra.yaml (which cannot distil from a teacher that saw the infrastructure
# view), so "w/o infrastructure images" is judged against this row as well as against the shipped
# model. Reuses the teacher encoder of train-base.yaml (run that first).
seed: 2
threads: 1
device: auto
out_dir: runs/train-seed2
data:
  train: [data/train]
stages:
  - name: student_nokd
    preset: base
    epochs: 8
    batch_size: 32
    lr: 1.0e-3
    infra_dropout: 0.15
    encoder_from: runs/train-base/teacher.pt
    freeze_encoder: true
