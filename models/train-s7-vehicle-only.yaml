# Session 7: "w/o infrastructure images" for train-s7-base.yaml: train-s6-vehicle-only.yaml plus
# the same auxiliary hazard target (which the vehicle view alone cannot decide: in the hidden-hazard
# worlds the arm is empty in half of them and the parked vehicle hides it from the ego's camera).
seed: 1
threads: 1
device: auto
out_dir: runs/s7-vonly
data:
  train: [data/s6-train]
stages:
  - name: teacher_noinfra
    preset: teacher
    epochs: 3
    batch_size: 32
    lr: 5.0e-4
    semantic_weight: 10
    hazard_weight: 10
    ablations: {infrastructure: false}
  - name: student_noinfra
    preset: base
    epochs: 8
    batch_size: 32
    lr: 1.0e-3
    hazard_weight: 10
    encoder_from: teacher_noinfra
    freeze_encoder: true
    distill_from: teacher_noinfra
    ablations: {infrastructure: false}
