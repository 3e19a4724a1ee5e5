# Session 12, control arm, stage 3 of 3 (seed 2): the vehicle-only planner, 2 epochs from the
# encoder_only stage train-s12-vcells-seed2.yaml, schedule as train-s12-token-seed2.yaml.
seed: 2
threads: 1
device: auto
out_dir: runs/s12-vonly-seed2
data:
  train: [data/s10-train]
  val: [data/s12-val]          # teacher-forced L_gen on unseen worlds, as the token arm reports
stages:
  - name: teacher_noinfra
    preset: teacher
    epochs: 2
    batch_size: 32
    lr: 3.0e-4
    init_from: runs/s12-vcells-seed2/cells_noinfra.pt
    ablations: {infrastructure: false}
