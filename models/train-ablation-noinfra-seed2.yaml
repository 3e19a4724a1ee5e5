# Second seed (student init, shuffling, dropout draws) of train-ablation-noinfra.yaml, same frozen teacher encoder.
# "w/o infrastructure images" ablation: the base student with the vehicle view only. It reuses
# the teacher's frozen image encoder from train-base.yaml (run that first) and does not distil
# (the teacher saw the infrastructure view).
seed: 2
threads: 1
device: auto
out_dir: runs/train-seed2
data:
  train: [data/train]
stages:
  - name: student_noinfra
    preset: base
    epochs: 8
    batch_size: 32
    lr: 1.0e-3
    encoder_from: runs/train-base/teacher.pt
    freeze_encoder: true
    ablations: {infrastructure: false}
