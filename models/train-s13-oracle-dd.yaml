# Session 13 (seed 1): does the decoder use a correct RSU hazard map once it cannot read the
# expert's braking off its own teacher-forced inputs? train-s12-oracle.yaml (hazard token fed
# the hazard-cell targets, 2 epochs from the vehicle-only stage 1) plus decoder_input_dropout 0.5
# (trainer.hpp). Evaluate with seal-eval --oracle-hazard-map; its control is
# train-s13-vonly-dd.yaml (the same dropout, vehicle view only).
seed: 1
threads: 1
device: auto
out_dir: runs/s13-oracle-dd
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
    decoder_input_dropout: 0.5
    init_from: runs/s11-warm-stage1/teacher_noinfra_epoch004.pt
