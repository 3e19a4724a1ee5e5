# The shipped student of train-base.yaml reading the whole scene description: text_max_tokens
# 128 instead of the preset's 40 (descriptions are 40-121 tokens, median 80; at 40 the list of
# road users and, in snow / fog frames, often the light state were cut off). Same frozen teacher
# encoder and distillation (the teacher keeps its own 40 tokens). Run train-base.yaml first.
seed: 1
threads: 1
device: auto
out_dir: runs/train-text128
data:
  train: [data/train]
stages:
  - name: student
    preset: base
    text_max_tokens: 128
    epochs: 8
    batch_size: 32
    lr: 1.0e-3
    infra_dropout: 0.15
    encoder_from: runs/train-base/teacher.pt
    freeze_encoder: true
    distill_from: runs/train-base/teacher.pt
