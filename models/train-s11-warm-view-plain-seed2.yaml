# Session 11 (seed 2), warm start without the auxiliary targets, with-view arm: train-s11-warm-view-seed2.yaml
# with semantic_weight, hazard_weight and hazard_cell_weight 0 (the paper's objective only), so
# that the gradient-norm clip (grad_clip 1) is not shared with auxiliary losses that grow with the
# infrastructure view. Like for like with train-s11-warm-vonly-plain-seed2.yaml.
seed: 2
threads: 1
device: auto
out_dir: runs/s11-warm-view-plain-seed2
data:
  train: [data/s10-train]
stages:
  - name: teacher
    preset: teacher
    epochs: 2
    batch_size: 32
    lr: 3.0e-4
    infra_dropout: 0.15
    init_from: runs/s11-warm-stage1-seed2/teacher_noinfra_epoch004.pt
