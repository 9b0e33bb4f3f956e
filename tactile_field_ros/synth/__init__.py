# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The synthetic world: procedural objects, renderer, GelSight Mini and mocap simulators, capture runs.

It stands in for hardware and a dataset (DESIGN section 6). Modules, one job each:

* ``objects``: seeded plants, light and heavy objects (``make_object``, ``make_objects``) built from
  the analytic SDFs of ``sdf``, with per-part materials and tactile response from ``tactile``;
* ``raycast`` / ``render`` / ``camera_sweep``: sphere-traced posed RGB views (D435-like intrinsics),
  depth and silhouettes, capture orbits (70 views) and evaluation spheres (120 views);
* ``gelsight_sim`` / ``press``: gel height maps, force-controlled presses, 24x32 pressure truth and
  shaded 320x240 tactile images, calibration ball presses;
* ``mocap_sim`` / ``trajectory`` / ``natnet``: tracked poses at 120 Hz with noise, latency, clock
  offset and dropouts, and NatNet 3.x FrameOfData packets;
* ``capture``: the scripted capture as a time-ordered stream of core messages
  (``capture_stream(obj, config)``) and its metadata; ``contact_sheet``: a PNG to look at;
* ``ground_truth``: sigma(x) and the true tactile field, for evaluation only.
"""
