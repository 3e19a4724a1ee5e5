# Session 17 (seed 8, the replication in models/session17-replication.mk): the recipe of train-s15-fcoracle.yaml (the planner trained on the oracle map in its
# hazard token, run on its own RSU hazard head) started from the cell stage trained on 3.9x the
# worlds, train-s16-bigcells-seed8.yaml, instead of session 15's.
seed: 8
threads: 1
device: auto
out_dir: runs/s17-bigoracle-seed8
data:
  train: [data/s10-train]
  val: [data/s12-val]
stages:
  - name: teacher
    preset: teacher
    epochs: 2
    batch_size: 32
    lr: 3.0e-4
    infra_dropout: 0.15
    hazard_cell_weight: 5
    hazard_token: true
    hazard_context: true
    oracle_hazard_map: true
    init_from: runs/s16-bigcells-seed8/cells.pt
