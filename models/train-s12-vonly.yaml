# Session 12, control arm, stage 3 of 3 (seed 1): the vehicle-only planner, 2 epochs from the
# encoder_only stage train-s12-vcells.yaml, schedule as train-s12-token.yaml.
seed: 1
threads: 1
device: auto
out_dir: runs/s12-vonly
data:
  train: [data/s10-train]
  val: [data/s12-val]          # teacher-forced L_gen on unseen worlds, as the token arm reports
stages:
  - name: teacher_noinfra
    preset: teacher
    epochs: 2
    batch_size: 32
    lr: 3.0e-4
    init_from: runs/s12-vcells/cells_noinfra.pt
    ablations: {infrastructure: false}
