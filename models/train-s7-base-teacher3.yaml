# Session 7, seed 3: the teacher stage of train-s6-base.yaml on data/s7-train (1200 worlds x 4
# frames instead of 300 x 16: the same frame budget, four times the worlds, so that memorising a
# world's outcome pays less than reading the RSU view) plus the auxiliary hazard target
# (hazard_weight, trainer.hpp). Pairs with train-s7-vehicle-only-teacher3.yaml.
seed: 3
threads: 1                 # one LibTorch thread: on the shared 2-core machine 2 threads were 30x slower
device: auto
out_dir: runs/s7-base-t3
data:
  train: [data/s7-train]
stages:
  - name: teacher
    preset: teacher
    epochs: 3
    batch_size: 32
    lr: 5.0e-4
    infra_dropout: 0.15
    semantic_weight: 10      # dense pre-training of the encoder on seal/semantic maps (both views)
    hazard_weight: 10        # BCE of the head; L_gen is ~25-80 per sample, so 1 barely registers
