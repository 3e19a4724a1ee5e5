# Session 6: the pipeline of train-s5-base.yaml on data/s6-train, the hidden-hazard worlds with the
# RSU's longer lens up the occluded arm (seal-gen since session 6; same command and seeds as
# data/s5b-train, models/README.md). Pairs with train-s6-vehicle-only.yaml.
seed: 1
threads: 1                 # one LibTorch thread: on the shared 2-core machine 2 threads were 30x slower
device: auto
out_dir: runs/s6-base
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
  - name: student            # shipped model: frozen teacher encoder (token cache) + distillation
    preset: base
    epochs: 8
    batch_size: 32
    lr: 1.0e-3
    infra_dropout: 0.15
    encoder_from: teacher
    freeze_encoder: true
    distill_from: teacher
