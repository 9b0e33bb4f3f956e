# Tiny model, photometric loss only: the baseline (the paper's "LRM" row). Paths are relative to this file.
model: tiny
dataset: ../../../data/dataset
out_dir: ../../../runs/tiny_photometric_only
mode: photometric_only
epochs: 20
batch_size: 4
lr: 5.0e-3
lr_min: 1.0e-4
freeze: []
side_views: 2
patch_size: 32
device: cpu
seed: 0
name: tiny_photometric_only
