# System 1: the audiovisual attention model for human detection and localization of
# R. Ratajczak, D. Pellerin, Q. Labourey, C. Garbay, "A Fast Audiovisual Attention Model for
# Human Detection and Localization on a Companion Robot", VISUAL 2016 (§III), as a graph of
# generic nodes. Every value the paper gives is used as given; every value it leaves open is
# marked "open:" with the reason for the choice.
#
#   Step 1  Xtion: color + registered depth 640 x 480 at 30 FPS, two microphones at 44.1 kHz
#   Step 2  color -> gray, reference images ref = a*x + (1-a)*ref (a = 0.8 gray, 0.2 depth);
#           audio: 6th-order Butterworth low-pass at 4 kHz, energy threshold on 33 ms buffers
#   Step 3  static: spectral residual saliency (64 x 64) and depth bias (64 x 64, 3 x 3 closing)
#           dynamic: fine motion (7 x 7 mean of |ref_t - ref_t-1|) -> spectral residual;
#           coarse 3D motion (64 x 64 gray + depth differences, 60 %, blobs >= 40 px), only
#           when fine motion was detected; sound (ITD over the 33 ms buffer -> vertical Gaussian)
#   Step 4  saliency x depth bias, then + 0.6 fine, + 0.6 coarse, + 0.3 sound, normalized
#   Step 5  boxes over the areas >= 50 % of the maximum, ranked by mean saliency; "human
#           present" if a fine motion or a sound was detected
#
# Outputs (relative paths: `--out DIR` puts them in DIR):
#   ratajczak2016.avi    the color image with the fused map as a heat map and the boxes
#   ratajczak2016.jsonl  per frame one "objects" record (the ranked boxes, each with the
#                        attributes present, motion, sound, area, peak) and one "vector"
#                        record [present, motion, sound]
#   truth.jsonl          the simulator's truth objects of each frame (people with their boxes,
#                        visibility and speaking flag), for evaluation; empty on recordings
#                        without truth
#
# Run on the simulated living room (configs/scenes/living_room.yaml, 20 s, 600 frames):
#   saccade run configs/ratajczak2016.yaml --out out/sys1
#   saccade run configs/ratajczak2016.yaml --out out/sys1 --set camera.end=5     (first 5 s)
# Run on recordings (the files sim_record_xtion.yaml writes; any color video or image folder,
# 16-bit PNG depth in mm, a stereo WAV; depth, audio and truth may be left out, and the
# stages fed by them then drop out of the fusion):
#   saccade run configs/ratajczak2016.yaml --out out/sys1-rec \
#     --set camera.backend=file --set camera.color=rec/recording/xtion/color \
#     --set camera.depth=rec/recording/xtion/depth --set camera.audio=rec/recording/xtion/audio.wav \
#     --set camera.truth=rec/recording/xtion/truth.jsonl
# (paths given with --set are relative to the current directory). The visual path alone on a
# plain video is configs/ratajczak2016_video.yaml.
saccade: 1
name: ratajczak2016
mode: replay
threads: 1
nodes:
  # Step 1: data retrieval.
  camera:
    plugin: saccade.drivers.xtion
    params: { backend: sim, scene: scenes/living_room.yaml, fps: 30 }

  # Step 2: preprocessing. temporal_blend converts color to gray (BT.601) before blending and
  # gives GRAY32F in gray levels; for DEPTH16 it gives DEPTH32F in metres and keeps the
  # previous reference where the current frame has a hole (the paper blends depth "to smooth
  # the depth holes").
  gray_reference:
    plugin: saccade.image.temporal_blend
    inputs: { image: camera.color }
    params: { alpha: 0.8, grayscale: true }
  depth_reference:
    plugin: saccade.image.temporal_blend
    inputs: { image: camera.depth }
    params: { alpha: 0.2 }
  lowpass:
    plugin: saccade.audio.butterworth
    inputs: { audio: camera.audio }
    params: { type: lowpass, order: 6, cutoff: 4000 }
  gate:
    plugin: saccade.audio.energy_gate
    inputs: { audio: lowpass.filtered }
    # open: the paper set its threshold from 33 ms energies with and without external sound,
    # without giving it. Calibrated the same way on the simulated robot (`--set
    # gate.calibrate=true`): its ego and room noise after the low-pass peaks at 1.4e-6
    # (-58.4 dBFS) while nobody speaks (6-9 s); speech at 2.5-4.5 m gives a median of 4e-6 to
    # 1e-5. 3e-6 = that peak + 3 dB. Recalibrate on a real robot (docs/nodes/audio.md).
    params: { buffer_ms: 33, threshold: 3.0e-6 }

  # Step 3, static path.
  saliency:
    plugin: saccade.saliency.spectral_residual
    inputs: { image: gray_reference.reference }
    # open: the width of the paper's 7 x 7 Gaussian. Hou & Zhang give sigma = 8 (so does
    # OpenCV contrib's implementation), which truncated to 7 x 7 is nearly a box mean; it
    # joins the salient parts of a person into larger areas than the node's default 1.4 px.
    # Living room, 2.5-5.5 s (walking), pixel area of the boxes against the truth body boxes:
    # recall 0.17 -> 0.29, precision 0.79 -> 0.76. The price: with no motion and no sound the
    # top box lies on the table's corner rather than on the seated person's head.
    # open: the map is |IDFT| (`magnitude: amplitude`), as §III.D.1 describes it: no squaring,
    # which Hou & Zhang (and OpenCV contrib) add. It is what the paper's own first row of
    # Table II points to: saliency alone, no decision, P 22 / R 29 % there; on our evaluation
    # set 26 / 26 with the amplitude, 29 / 9 with the square (areas at >= 50 % of a squared
    # map are a third the size). Full model, decision yes: P 0.48 -> 0.47, F 0.24 -> 0.34
    # (measured before the scenes' people had idle behaviour; docs/systems.md §1).
    params: { size: 64, mean_size: 3, blur_size: 7, blur_sigma: 8, magnitude: amplitude }
  depth_bias:
    plugin: saccade.saliency.depth_bias
    inputs: { depth: depth_reference.reference }
    # open: the paper inverts the depth without a formula; 1 - d / 6 m, 6 m being about the
    # far limit of the Xtion's structured light (beyond: no information = 0).
    params: { size: 64, max_depth: 6.0, closing: 3 }

  # Step 3, dynamic path.
  fine_motion:
    plugin: saccade.motion.mean_abs_diff
    inputs: { image: gray_reference.reference }
    # open: the paper learned "fine motion detected" from data (its Table I) without giving
    # a threshold; 8 gray levels of the 7 x 7 mean lies above the sensor noise left in the
    # reference (1-3 levels) and well below a walking person's edges (tens).
    params: { kernel: 7, threshold: 8 }
  fine_motion_bias:
    plugin: saccade.saliency.spectral_residual      # "the process of III.D.1" on the difference
    inputs: { image: fine_motion.motion }
    # open: a spectral residual is scale-invariant, so the noise of a still scene would give a
    # full-frame bias; a difference image whose 64 x 64 standard deviation is at most
    # flat_epsilon gray levels counts as "no motion" and gives a zero bias (skipped by the
    # fusion). 0.25: in the living room still frames (0-2 s, 6-9 s) stay below it, while 0.5
    # dropped the bias on 22 of 89 walking frames with fine motion detected (2.5-5.5 s).
    # magnitude: as `saliency`, the same process.
    params: { size: 64, mean_size: 3, blur_size: 7, blur_sigma: 8, flat_epsilon: 0.25,
              magnitude: amplitude }
  coarse_motion:
    plugin: saccade.motion.coarse_blobs
    inputs:
      gray: gray_reference.reference
      depth: { from: depth_reference.reference, sync: exact }
      gate: { from: fine_motion.detected, sync: exact }    # only when fine motion was detected
    # open: the band width per depth (the paper: "size depends on the mean depth"); 6.5 px*m
    # makes a 0.45 m wide person about 4 sigma wide on the 64-px map through 58 deg.
    # kernel 7: "(2) is applied on the subsampled reference images", i.e. Eq. 2 with its 7 x 7
    # mean, which joins a walker's two thin edges into one blob (Table II's coarse row: recall
    # 9 -> 17 % with it). open: how to subsample to 64 x 64. `linear` (bilinear gray, nearest
    # depth) costs a tenth of `area` at 640 x 480 and keeps sharper differences.
    params: { size: 64, kernel: 7, fraction: 0.6, min_area: 40, sigma_at_1m: 6.5,
              interpolation: linear }
  sound:
    plugin: saccade.audio.itd_localizer
    # Fired by each frame's filtered audio block (1470 samples at 30 FPS, the paper's 33 ms
    # buffer), gated by the energy gate's decision on the same block; the bias is all zero when
    # the gate says no sound, so it never outlives the sound.
    inputs:
      audio: lowpass.filtered
      gate: { from: gate.detected, sync: latest, max_age_ms: 34 }
    # The paper's "moving window of 20 samples" is the lag range, derived from the geometry:
    # 0.1475 m / 343 m/s at 44.1 kHz = 19 samples. open: the Gaussian's width, 4 px of 64.
    params: { spacing: 0.1475, speed_of_sound: 343, hfov_deg: 58, width: 64, height: 64,
              sigma: 4 }

  # Step 4: fusion. Every map of a frame carries the frame's timestamp, so `exact` takes the
  # maps of this frame (audio blocks are stamped with their frame's time).
  static_map:
    plugin: saccade.fusion.product
    inputs:
      a: saliency.saliency
      b: { from: depth_bias.bias, sync: exact }
  fused:
    plugin: saccade.fusion.weighted_sum
    inputs:
      base: static_map.fused
      in0: { from: fine_motion_bias.saliency, sync: exact }
      in1: { from: coarse_motion.bias, sync: exact }
      in2: { from: sound.bias, sync: exact }
    # open: whether the map built so far is weighted too; `add` reads "weighted additions"
    # literally (S + w*bias, normalized after each step).
    params: { weights: [0.6, 0.6, 0.3], names: "fine,coarse,sound", combine: add }

  # Step 5: human positions.
  attention:
    plugin: saccade.attention.boxes
    inputs:
      map: fused.fused
      image: { from: camera.color, sync: exact }     # boxes in the camera's pixels
    # open: the paper sets no minimum area; 4 map pixels (a 20 x 15 px box at 640 x 480):
    # a person at 6 m still spans about 4 x 20 map pixels.
    params: { fraction: 0.5, min_area: 4 }
  decision:
    plugin: saccade.attention.presence
    inputs:
      boxes: attention.objects
      motion: { from: fine_motion.detected, sync: exact }
      # the gate's decision for this frame's audio (stamped with its last buffer's start,
      # up to 33 ms before the frame)
      sound: { from: gate.detected, sync: latest, max_age_ms: 34 }
    params: { keep: all }      # keep: present = the "decision: yes" rows of Table II

  # Outputs.
  view:
    plugin: saccade.io.overlay
    inputs:
      image: camera.color
      map: { from: fused.fused, sync: exact }
      objects: { from: decision.objects, sync: exact }
    params: { alpha: 0.35, colormap: jet, thickness: 2 }
  video:
    plugin: saccade.io.video_writer
    inputs: { image: view.rendered }
    params: { path: ratajczak2016.avi, fourcc: MJPG, fps: 30 }
  boxes_log:
    plugin: saccade.io.jsonl_writer
    trigger: objects
    inputs:
      objects: decision.objects
      vector: { from: decision.present, sync: exact }
    params: { path: ratajczak2016.jsonl }
  truth_log:
    plugin: saccade.io.jsonl_writer
    inputs: { objects: camera.truth_objects }
    params: { path: truth.jsonl }
