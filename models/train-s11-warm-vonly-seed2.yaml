# Session 11 (seed 2 of the same recipe), warm start, vehicle-only arm ("w/o infrastructure images"): train-s11-warm-view-seed2.yaml
# without the view (and so without its hazard-cell target): 2 more epochs from the same
# vehicle-only 4-epoch teacher with the same schedule.
seed: 2
threads: 1
device: auto
out_dir: runs/s11-warm-vonly-seed2
data:
  train: [data/s10-train]
stages:
  - name: teacher_noinfra
    preset: teacher
    epochs: 2
    batch_size: 32
    lr: 3.0e-4
    semantic_weight: 10
    hazard_weight: 10
    init_from: runs/s11-warm-stage1-seed2/teacher_noinfra_epoch004.pt
    ablations: {infrastructure: false}
