# Session 14 control (seed 1): vehicle only, 2 epochs from the same start as the with-view arms
# train-s14-ctxoracle.yaml / train-s14-ctxtoken.yaml (the ego-conditioned cell stage
# train-s14-ctxcells.yaml, whose image encoder, text encoder and ego MLP the cell target
# retrained), so that the two differ only in the RSU view (and its hazard token) in these 2
# epochs. Otherwise as train-s11-warm-vonly-plain.yaml.
seed: 1
threads: 1
device: auto
out_dir: runs/s14-ctxvonly
data:
  train: [data/s10-train]
stages:
  - name: teacher_noinfra
    preset: teacher
    epochs: 2
    batch_size: 32
    lr: 3.0e-4
    init_from: runs/s14-ctxcells/cells.pt
    ablations: {infrastructure: false}
