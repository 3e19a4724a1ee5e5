# Session 6: "w/o infrastructure images" like for like on data/s6-train: the pipeline of
# train-s5-vehicle-only.yaml (vehicle-only teacher with semantic pre-training, frozen-encoder
# student distilling from it); pairs with train-s6-base.yaml.
seed: 1
threads: 1
device: auto
out_dir: runs/s6-vonly
data:
  train: [data/s6-train]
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
