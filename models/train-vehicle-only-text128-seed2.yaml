# Student seed 2 of train-vehicle-only-text128.yaml.
# "w/o infrastructure images" twin of train-text128.yaml: the vehicle-only student reading the
# whole description, from the vehicle-only teacher of train-vehicle-only.yaml (run it first).
seed: 2
threads: 1
device: auto
out_dir: runs/train-vonly-text128-seed2
data:
  train: [data/train]
stages:
  - name: student_noinfra
    preset: base
    text_max_tokens: 128
    epochs: 8
    batch_size: 32
    lr: 1.0e-3
    encoder_from: runs/train-vonly/teacher_noinfra.pt
    freeze_encoder: true
    distill_from: runs/train-vonly/teacher_noinfra.pt
    ablations: {infrastructure: false}
