# Diagnostic run: the full base student (infrastructure view on) without distillation, with a
# higher infrastructure dropout, to separate the effect of the 1-epoch teacher from the effect of
# the infrastructure view. Reuses the teacher encoder of train-base.yaml (run that first).
seed: 1
threads: 1
device: auto
out_dir: runs/train-base
data:
  train: [data/train]
stages:
  - name: student_nokd
    preset: base
    epochs: 4
    batch_size: 32
    lr: 1.0e-3
    infra_dropout: 0.3
    encoder_from: runs/train-base/teacher.pt
    freeze_encoder: true
