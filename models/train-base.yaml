# Training config of the session 3-4 checkpoint (superseded in session 5 by models/train-s5-base.yaml; see models/README.md).
# Data: data/train = seal-gen --seed 301 --sequences 300 --frames-per-sequence 16 --resolution 640x360,
# plus seal-weather --seed 31 snow + fog versions of sequences 0000-0099 (commands in models/README.md).
seed: 1
threads: 1                 # one LibTorch thread: on the shared 2-core machine 2 threads were 30x slower
device: auto
out_dir: runs/train-base
final: runs/train-base/seal-base.pt   # the shipped file comes from train-s5-base.yaml now
data:
  train: [data/train]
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
