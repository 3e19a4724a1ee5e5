# Session 6: the whole pipeline of train-s5-base.yaml (teacher and student) with seed 2, so that the
# "w/o infrastructure images" comparison varies the teacher too. Pairs with
# train-s5-vehicle-only-teacher2.yaml. Not the shipped checkpoint (no final:).
seed: 2
threads: 1                 # one LibTorch thread: on the shared 2-core machine 2 threads were 30x slower
device: auto
out_dir: runs/s5b-base-t2
data:
  train: [data/s5b-train]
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
