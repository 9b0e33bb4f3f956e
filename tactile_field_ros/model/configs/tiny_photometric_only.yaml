# Tiny model, photometric loss only: the baseline (the paper's "LRM" row). Paths are relative to this file.
# Made by scripts/train_tiny.sh; ours (tiny_tactile.yaml) fine-tunes this run with the full loss.
# The camera-projection prior on the transformer's cross-attention (model/projection_bias.py, sigma = 1 patch):
# without it both tiny runs predicted nearly the same centred blob for every input; with it this run ends at
# photometric loss 0.016 instead of 0.027 and its occupancy scores IoU 0.033 / Chamfer 0.637 / F1 0.063 instead
# of 0.024 / 0.733 / 0.038 (8 held-out objects x 6 views). Ours inherits it (it fine-tunes this checkpoint).
model: {preset: tiny, cross_attn_projection_sigma: 1.0}
dataset: ../../../data/dataset
out_dir: ../../../runs/tiny_photometric_only
mode: photometric_only
epochs: 100             # an upper bound: the wall-clock budget ends the run (lr_schedule: time)
max_minutes: 24.0       # with ours' 6 min: a 30 min training budget on 2 cores
lr_schedule: time       # cosine over the 24 minutes, so it completes whatever the step rate
batch_size: 4
lr: 1.0e-3              # the paper's 5e-3 fine-tunes a pretrained LRM; from scratch: a lower peak + warm-up
lr_multipliers: {pos_embed: 10.0}   # triplane query tokens at 1e-2: at the base rate the field stayed position-independent
lr_min: 1.0e-5
warmup_steps: 100
betas: [0.9, 0.95]
freeze: []
side_views: 2
patch_size: 16          # 16x16 patches of views resized to 16..64 px: 4x fewer rays than 32, more steps
render_res_min: 16
render_res_max: 64
bg_color: [1.0, 1.0, 1.0]   # the dataset's rendered views have a white (segmented) background
device: cpu
num_threads: 1          # as the shipped run (it trained beside a short probe run on the other core)
seed: 0
name: tiny_photometric_only
