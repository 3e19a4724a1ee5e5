# Session 14 (seed 3): one model, trained like the oracle map arm. Warm-started from the
# ego-conditioned cell stage train-s14-ctxcells-seed3.yaml; in training the hazard token reads the
# hazard-cell targets (oracle_hazard_map) while the cell head keeps learning them
# (hazard_cell_weight), so that at inference the model's own head feeds the token (seal-eval
# without --oracle-hazard-map). train-s14-ctxtoken-seed3.yaml is the same with the head's own map
# in training.
seed: 3
threads: 1
device: auto
out_dir: runs/s14-ctxoracle-seed3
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
    init_from: runs/s14-ctxcells-seed3/cells.pt
