# Ablation "w/o description" (the paper's main ablation table): the base student with `description: false`,
# otherwise exactly the shipped student's stage of train-base.yaml (frozen teacher encoder,
# distillation from the same teacher). Run train-base.yaml first; compare with models/seal-base.pt.
seed: 1
threads: 1
device: auto
out_dir: runs/train-base
data:
  train: [data/train]
stages:
  - name: student_nodescription
    preset: base
    epochs: 8
    batch_size: 32
    lr: 1.0e-3
    infra_dropout: 0.15
    encoder_from: runs/train-base/teacher.pt
    freeze_encoder: true
    distill_from: runs/train-base/teacher.pt
    ablations: {description: false}
