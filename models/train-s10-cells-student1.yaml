# Session 10: the shipped pipeline's student stage (models/train-s5-base.yaml: frozen encoder,
# token cache, distillation) on data/s10-train, from the seed-1 teacher trained with the
# object-level RSU target (models/train-s10-cells-teacher1-e6.yaml; run that first).
seed: 1
threads: 1
device: auto
out_dir: runs/s10-cells-s1
data:
  train: [data/s10-train]
stages:
  - name: student
    preset: base
    epochs: 8
    batch_size: 32
    lr: 1.0e-3
    infra_dropout: 0.15
    encoder_from: runs/s10-cells-t1-e6/teacher.pt
    freeze_encoder: true
    distill_from: runs/s10-cells-t1-e6/teacher.pt
