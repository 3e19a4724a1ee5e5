# Session 7: train-s6-base.yaml (data/s6-train, same stages and seeds) plus the project's
# auxiliary hazard target (hazard_weight, trainer.hpp): a training-only head on the fused tokens
# predicts whether the expert will yield to a road user only the RSU camera sees now, so the
# fusion encoder has to carry what the infrastructure view shows up the hidden arm.
# Pairs with train-s7-vehicle-only.yaml (same objective, vehicle view only).
seed: 1
threads: 1                 # one LibTorch thread: on the shared 2-core machine 2 threads were 30x slower
device: auto
out_dir: runs/s7-base
data:
  train: [data/s6-train]
stages:
  - name: teacher            # larger model; trains (pre-trains) the image encoder end to end
    preset: teacher
    epochs: 3
    batch_size: 32
    lr: 5.0e-4
    infra_dropout: 0.15
    semantic_weight: 10      # dense pre-training of the encoder on seal/semantic maps (both views)
    hazard_weight: 10
  - name: student            # frozen teacher encoder (token cache) + distillation
    preset: base
    epochs: 8
    batch_size: 32
    lr: 1.0e-3
    infra_dropout: 0.15
    hazard_weight: 10
    encoder_from: teacher
    freeze_encoder: true
    distill_from: teacher
