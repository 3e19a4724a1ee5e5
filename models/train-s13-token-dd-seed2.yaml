# Session 13 (seed 2): the with-view planner on the RSU images themselves (no oracle): session 12's
# stage 3 (train-s12-token-seed2.yaml: hazard token, 2 epochs from the encoder-only cell stage
# runs/s12-cells-seed2) plus decoder_input_dropout 0.5 (trainer.hpp). Its vehicle-only
# control is train-s13-vonly-dd-seed2.yaml (the same dropout and schedule from stage 1).
seed: 2
threads: 1
device: auto
out_dir: runs/s13-token-dd-seed2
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
    decoder_input_dropout: 0.5
    init_from: runs/s12-cells-seed2/cells.pt
