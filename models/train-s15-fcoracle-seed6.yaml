# Session 16: seed 6 of train-s15-fcoracle.yaml (the planner trained on the oracle map in its
# hazard token while the cell head keeps learning; run on its own head), from
# train-s15-fcells-seed6.yaml.
seed: 6
threads: 1
device: auto
out_dir: runs/s15-fcoracle-seed6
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
    init_from: runs/s15-fcells-seed6/cells.pt
