# Student seed 2 (init, shuffling, dropout draws) of train-s6-vehicle-only.yaml's student, from the
# same vehicle-only teacher (run train-s6-vehicle-only.yaml first).
seed: 2
threads: 1
device: auto
out_dir: runs/s6-vonly-seed2
data:
  train: [data/s6-train]
stages:
  - name: student_noinfra
    preset: base
    epochs: 8
    batch_size: 32
    lr: 1.0e-3
    encoder_from: runs/s6-vonly/teacher_noinfra.pt
    freeze_encoder: true
    distill_from: runs/s6-vonly/teacher_noinfra.pt
    ablations: {infrastructure: false}
