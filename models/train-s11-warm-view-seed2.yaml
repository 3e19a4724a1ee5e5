# Session 11 (seed 2 of the same recipe), warm start, with-view arm: 2 more epochs from the vehicle-only 4-epoch teacher of
# train-s11-warm-stage1-seed2.yaml (init_from: the whole network and its semantic / hazard heads), now
# with the infrastructure view and the object-level RSU target of session 10. Like for like with
# train-s11-warm-vonly-seed2.yaml (same start, same schedule, no view).
seed: 2
threads: 1
device: auto
out_dir: runs/s11-warm-view-seed2
data:
  train: [data/s10-train]
stages:
  - name: teacher
    preset: teacher
    epochs: 2
    batch_size: 32
    lr: 3.0e-4
    infra_dropout: 0.15
    semantic_weight: 10      # now on both views
    hazard_weight: 10
    hazard_cell_weight: 50   # per RSU token: is the hidden road user the ego will yield to in this cell
    init_from: runs/s11-warm-stage1-seed2/teacher_noinfra_epoch004.pt
