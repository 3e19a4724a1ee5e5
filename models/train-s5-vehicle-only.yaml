# Session 5: "w/o infrastructure images" like for like on the hidden-hazard data: the pipeline of
# models/train-vehicle-only.yaml (vehicle-only teacher, semantic pre-training on the vehicle maps,
# then the frozen-encoder student distilling from it) on data/s5b-train, the data of
# models/train-s5-base.yaml; the only difference to that pipeline is the infrastructure view.
seed: 1
threads: 1
device: auto
out_dir: runs/s5b-vonly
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
