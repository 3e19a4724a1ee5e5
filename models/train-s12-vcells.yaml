# Session 12, control arm, stage 2 of 3 (seed 1): train-s12-cells.yaml without the
# infrastructure view: the image encoder trained alone on the vehicle view's semantic maps for the
# same 6 epochs (encoder_only), from the same vehicle-only stage 1. With train-s12-vonly.yaml
# after it, the two arms differ only in the RSU view and its hazard-cell target.
seed: 1
threads: 1
device: auto
out_dir: runs/s12-vcells
data:
  train: [data/s10-train]
stages:
  - name: cells_noinfra
    preset: teacher
    epochs: 6
    batch_size: 32
    lr: 5.0e-4
    encoder_only: true
    semantic_weight: 1
    init_from: runs/s11-warm-stage1/teacher_noinfra_epoch004.pt
    ablations: {infrastructure: false}
