# Session 17 (seed 7, the replication in models/session17-replication.mk): does the RSU hazard head gain from more training worlds?
# the recipe of train-s15-fcells.yaml (the frozen-context cell stage) on data/s10-train + data/s17-train
# (1001 + 2935 worlds; models/README.md "Session 16") for 3 epochs instead of 6 on data/s10-train
# alone (twice the steps). The text vocabulary stays data/s10-train's (vocabulary_from), the one
# of the stage-1 model it starts from. Compare its validation frame AUC per epoch
# (cells_log.csv val_hazard_auc) with fcells'.
seed: 7
threads: 1
device: auto
out_dir: runs/s16-bigcells-seed7
data:
  train: [data/s10-train, data/s17-train]
  val: [data/s12-val]
  vocabulary_from: [data/s10-train]
stages:
  - name: cells
    preset: teacher
    epochs: 3
    batch_size: 32
    lr: 5.0e-4
    infra_dropout: 0.0
    encoder_only: true
    semantic_weight: 1
    hazard_cell_weight: 5
    hazard_token: true
    hazard_context: true
    freeze_hazard_context: true
    init_from: runs/s11-warm-stage1-seed7/teacher_noinfra_epoch004.pt
