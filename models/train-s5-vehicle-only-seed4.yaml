# Student seed 4 (init, shuffling, dropout draws) of train-s5-vehicle-only.yaml's student, from the
# same vehicle-only teacher (run train-s5-vehicle-only.yaml first).
seed: 4
threads: 1
device: auto
out_dir: runs/s5b-vonly-seed4
data:
  train: [data/s5b-train]
stages:
  - name: student_noinfra
    preset: base
    epochs: 8
    batch_size: 32
    lr: 1.0e-3
    encoder_from: runs/s5b-vonly/teacher_noinfra.pt
    freeze_encoder: true
    distill_from: runs/s5b-vonly/teacher_noinfra.pt
    ablations: {infrastructure: false}
