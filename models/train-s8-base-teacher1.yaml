# Session 8, seed 1: train-s7-base-teacher1.yaml on data/s8-train instead of data/s7-train. The
# only change is the data: seal-gen --hazard-twins writes each hidden-hazard world twice, with
# the hazard present and absent (the same vehicle view in most pairs, different futures), so a
# world's vehicle view no longer tells its outcome and only the RSU image can.
# Pairs with train-s8-vehicle-only-teacher1.yaml.
seed: 1
threads: 1                 # one LibTorch thread: on the shared 2-core machine 2 threads were 30x slower
device: auto
out_dir: runs/s8-base-t1
data:
  train: [data/s8-train]
stages:
  - name: teacher
    preset: teacher
    epochs: 3
    batch_size: 32
    lr: 5.0e-4
    infra_dropout: 0.15
    semantic_weight: 10      # dense pre-training of the encoder on seal/semantic maps (both views)
    hazard_weight: 10        # BCE of the auxiliary hazard head (trainer.hpp)
