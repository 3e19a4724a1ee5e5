# Session 15, cross-fitting (seed 3, fold 1 of 2 left out): train-s14-ctxcells-seed3.yaml (image
# encoder + ego-conditioned RSU hazard-cell head alone, from the vehicle-only stage 1) on the
# training worlds of the other fold only. This head then marks the left-out worlds
# (seal-eval --world-folds 2 --fold 1 --hazard-maps-out), so that the planner stage
# train-s15-xfit-seed3.yaml can train on maps of the quality a head gives on worlds it never saw.
seed: 3
threads: 1
device: auto
out_dir: runs/s15-xfit-cells-f1-seed3
data:
  train: [data/s10-train]
  val: [data/s12-val]
  world_folds: 2          # cross-fitting: the training worlds dealt into 2 folds ...
  leave_out_fold: 1       # ... and fold 1 left out; its maps come from this head (seal-eval --world-folds 2 --fold 1)
stages:
  - name: cells
    preset: teacher
    epochs: 6
    batch_size: 32
    lr: 5.0e-4
    infra_dropout: 0.0
    encoder_only: true
    semantic_weight: 1       # both views' semantic maps, so the vehicle view's features stay
    hazard_cell_weight: 5    # per RSU token: is the hidden road user the ego will yield to here
    hazard_token: true       # the cell head is the model's own (config.hpp)
    hazard_context: true     # ... and reads the ego context: description + ego state (session 14)
    init_from: runs/s11-warm-stage1-seed3/teacher_noinfra_epoch004.pt
