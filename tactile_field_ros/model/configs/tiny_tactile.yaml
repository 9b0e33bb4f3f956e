# Tiny model, full tactile loss (paper §III-B): the "ours" run. Paths are relative to this file.
# As the paper fine-tunes a photometrically pretrained OpenLRM, ours fine-tunes the finished photometric-only
# run (tiny_photometric_only.yaml, 24 min of one core, with the camera-projection prior it inherits) with the
# full loss for 6 min of one core: 30 min of wall time in all (scripts/train_tiny.sh runs the two in turn).
# Departures from the paper, each measured (weights/EVALUATION.md):
# * lambda3 = 2.5 (paper 0.25): the paper's L_p is MSE + LPIPS; without local LPIPS weights ours is the MSE
#   alone, ~10x smaller, and at 0.25 the volumetric terms swamped it: the field filled the whole box and
#   renders went opaque (photometric 0.027 -> 0.046).
# * no freezing (paper: encoder + transformer frozen): the trunk here is a 24-min CPU run, not a pretrained
#   OpenLRM; trained whole, ours scores IoU 0.107 / Chamfer 0.647 / F1 0.125 vs 0.079 / 0.652 / 0.100 frozen.
# * a third of the voxel samples from the contact voxels (contact_fraction; unbiased, voxel_sampling.py).
# beta is the code's default 500 (the paper gives none); 50 scored the same here (0.107 / 0.647 / 0.125).
# Train: tactile-field train tactile_field_ros/model/configs/tiny_tactile.yaml (scripts/train_tiny.sh runs it).
model: tiny             # ignored with init: the architecture (and its projection prior) comes from the checkpoint
dataset: ../../../data/dataset
out_dir: ../../../runs/tiny_tactile
init: ../../../runs/tiny_photometric_only/tiny_photometric_only
mode: tactile
epochs: 100             # an upper bound: the wall-clock budget ends the run (lr_schedule: time)
max_minutes: 6.0        # + the 24 min of photometric pretraining: a 30 min budget
lr_schedule: time       # cosine over the 6 minutes, so it completes whatever the step rate
batch_size: 4
lr: 1.0e-3              # the paper's 5e-3 is for its large model; the tiny decoder's raw x100 output is sensitive
lr_min: 1.0e-5
warmup_steps: 50
betas: [0.9, 0.95]
freeze: []              # see above (the paper's: [encoder, camera_embedder, pos_embed, transformer])
loss: {w1: 0.8, w2: 0.2, lambda1: 0.5, lambda2: 1.0, lambda3: 2.5, lambda4: 0.5, beta: 500.0}  # see above
side_views: 2
patch_size: 16          # 16x16 patches of views resized to 16..64 px: 4x fewer rays than 32, more steps
render_res_min: 16
render_res_max: 64
bg_color: [1.0, 1.0, 1.0]   # the dataset's rendered views have a white (segmented) background
voxel_samples: 8192
object_fraction: 0.33
contact_fraction: 0.33
device: cpu
amp: false
num_threads: 1          # as the shipped run (it trained beside another fine-tune)
seed: 0
name: tiny_tactile
