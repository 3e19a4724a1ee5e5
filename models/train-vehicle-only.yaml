# "w/o infrastructure images", like for like: the whole shipped pipeline of train-base.yaml
# (semantic pre-trained teacher, then the frozen-encoder student distilling from it) with the
# vehicle view only. The teacher's encoder never sees an infrastructure image (its semantic
# pre-training uses the vehicle maps only) and the student distils from this vehicle-only
# teacher, so the only difference to models/seal-base.pt is the infrastructure view.
seed: 1
threads: 1
device: auto
out_dir: runs/train-vonly
data:
  train: [data/train]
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
