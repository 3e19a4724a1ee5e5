# Session 11 (seed 2), warm start without the auxiliary targets, vehicle-only arm: train-s11-warm-vonly-seed2.yaml
# with semantic_weight and hazard_weight 0. Like for like with train-s11-warm-view-plain-seed2.yaml.
seed: 2
threads: 1
device: auto
out_dir: runs/s11-warm-vonly-plain-seed2
data:
  train: [data/s10-train]
stages:
  - name: teacher_noinfra
    preset: teacher
    epochs: 2
    batch_size: 32
    lr: 3.0e-4
    init_from: runs/s11-warm-stage1-seed2/teacher_noinfra_epoch004.pt
    ablations: {infrastructure: false}
