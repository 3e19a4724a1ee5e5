# Session 12, diagnostic (seed 1): train-s12-oracle.yaml with the oracle map times 10
# (oracle_hazard_scale). With the map at 1 the token's layer, starting at zero, grows by about lr
# per AdamW step and the planner's training L_gen fell only 0.07-0.08 below the view without a
# token in 2 epochs; a larger input makes the same weights count 10 times more.
seed: 1
threads: 1
device: auto
out_dir: runs/s12-oracle10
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
    hazard_token: true
    oracle_hazard_map: true
    oracle_hazard_scale: 10  # the map times 10, so the zero-initialised token layer matters sooner
    init_from: runs/s11-warm-stage1/teacher_noinfra_epoch004.pt
