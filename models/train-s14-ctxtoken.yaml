# Session 14, stage 3 of 3 (seed 1): as train-s12-token.yaml (the planner with the RSU view and
# the hazard token, 2 epochs, lr 3e-4) but warm-started from the ego-conditioned cell stage
# train-s14-ctxcells.yaml (hazard_context: the token's head reads the description and the
# ego state). Compared with the vehicle-only arm train-s11-warm-vonly-plain.yaml (2 epochs
# from the same stage 1) and the oracle map arm train-s12-oracle.yaml.
seed: 1
threads: 1
device: auto
out_dir: runs/s14-ctxtoken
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
    init_from: runs/s14-ctxcells/cells.pt
