# Session 13 (seed 2): the vehicle-only control of train-s13-oracle-dd-seed2.yaml: session 11's
# vehicle-only arm (train-s11-warm-vonly-plain-seed2.yaml, 2 epochs from the same stage 1) with
# decoder_input_dropout 0.5 (trainer.hpp).
seed: 2
threads: 1
device: auto
out_dir: runs/s13-vonly-dd-seed2
data:
  train: [data/s10-train]
  val: [data/s12-val]
stages:
  - name: teacher_noinfra
    preset: teacher
    epochs: 2
    batch_size: 32
    lr: 3.0e-4
    decoder_input_dropout: 0.5
    init_from: runs/s11-warm-stage1-seed2/teacher_noinfra_epoch004.pt
    ablations: {infrastructure: false}
