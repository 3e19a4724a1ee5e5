# Session 12, stage 2 of 3 (seed 2): the image encoder and the RSU hazard-cell head trained
# alone (encoder_only: text, fusion and decoder keep the weights of the vehicle-only stage 1,
# train-s11-warm-stage1-seed2.yaml), so that the planner stage after it (train-s12-token-seed2.yaml)
# starts from an encoder that already marks where the road user is whom only the RSU camera
# sees. Scored every epoch on data/s12-val (unseen worlds): val cells BCE vs the best constant,
# frame AUC (seal-train's epoch line and the CSV).
seed: 2
threads: 1
device: auto
out_dir: runs/s12-cells-seed2
data:
  train: [data/s10-train]
  val: [data/s12-val]
stages:
  - name: cells
    preset: teacher
    epochs: 6
    batch_size: 32
    lr: 5.0e-4
    infra_dropout: 0.0
    encoder_only: true
    semantic_weight: 1       # both views' semantic maps, so the vehicle view's features stay
    hazard_cell_weight: 5    # per RSU token: is the hidden road user the ego will yield to here
    hazard_token: true       # the cell head is the model's own (config.hpp)
    init_from: runs/s11-warm-stage1-seed2/teacher_noinfra_epoch004.pt
