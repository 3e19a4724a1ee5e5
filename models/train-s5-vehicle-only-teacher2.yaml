# Session 6: the whole pipeline of train-s5-vehicle-only.yaml (vehicle-only teacher and student)
# with seed 2; pairs with train-s5-base-teacher2.yaml.
seed: 2
threads: 1
device: auto
out_dir: runs/s5b-vonly-t2
data:
  train: [data/s5b-train]
stages:
  - name: teacher_noinfra
    preset: teacher
    epochs: 3
    batch_size: 32
    lr: 5.0e-4
    semantic_weight: 10
    ablations: {infrastructure: false}
  - name: student_noinfra
    preset: base
    epochs: 8
    batch_size: 32
    lr: 1.0e-3
    encoder_from: teacher_noinfra
    freeze_encoder: true
    distill_from: teacher_noinfra
    ablations: {infrastructure: false}
