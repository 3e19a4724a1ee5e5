# Session 10: "w/o infrastructure images" like for like with models/train-s10-cells-student1.yaml:
# the same student stage without the infrastructure view, from the seed-1 6-epoch vehicle-only
# teacher (models/train-s9-vehicle-only-teacher1-e6.yaml; data/s9-train = data/s10-train's images).
seed: 1
threads: 1
device: auto
out_dir: runs/s10-vonly-s1
data:
  train: [data/s10-train]
stages:
  - name: student_noinfra
    preset: base
    epochs: 8
    batch_size: 32
    lr: 1.0e-3
    encoder_from: runs/s9-vonly-t1-e6/teacher_noinfra.pt
    freeze_encoder: true
    distill_from: runs/s9-vonly-t1-e6/teacher_noinfra.pt
    ablations: {infrastructure: false}
