# The visual path of System 1 (Ratajczak et al. 2016, configs/ratajczak2016.yaml) on a plain
# color video: no depth and no sound, so the depth bias, the coarse 3D motion (which needs
# depth) and the sound bias drop out. What remains is the paper's static saliency plus the
# fine motion bias, with the paper's parameters:
#
#   gray reference (a = 0.8) -> spectral residual (64 x 64)                  = static map
#                            -> 7 x 7 mean of |ref_t - ref_t-1| -> spectral residual = fine bias
#   static map + 0.6 fine bias (normalized) -> boxes >= 50 % of the maximum
#   "human present" if a fine motion was detected
#
# Default input: the pedestrian clip of Debian's opencv-doc package (768 x 576, 10 FPS):
#   saccade run configs/ratajczak2016_video.yaml --out out/vtest
#   saccade run configs/ratajczak2016_video.yaml --out out/clip --set camera.path=clip.mp4
# Outputs in --out: ratajczak2016_video.avi (heat map of the fused map + boxes) and
# ratajczak2016_video.jsonl (per frame the ranked boxes and [present, motion, sound]).
# The values the paper leaves open are those of configs/ratajczak2016.yaml, where each is
# explained.
saccade: 1
name: ratajczak2016_video
mode: replay
threads: 1
nodes:
  camera:
    plugin: saccade.io.video_source
    params: { path: /usr/share/doc/opencv-doc/examples/data/vtest.avi, fps: 0, format: bgr8 }
  gray_reference:
    plugin: saccade.image.temporal_blend
    inputs: { image: camera.image }
    params: { alpha: 0.8, grayscale: true }
  saliency:
    plugin: saccade.saliency.spectral_residual
    inputs: { image: gray_reference.reference }
    params: { size: 64, mean_size: 3, blur_size: 7, blur_sigma: 8,       # open: see ratajczak2016.yaml
              magnitude: amplitude }
  fine_motion:
    plugin: saccade.motion.mean_abs_diff
    inputs: { image: gray_reference.reference }
    params: { kernel: 7, threshold: 8 }                    # open: see ratajczak2016.yaml
  fine_motion_bias:
    plugin: saccade.saliency.spectral_residual
    inputs: { image: fine_motion.motion }
    params: { size: 64, mean_size: 3, blur_size: 7, blur_sigma: 8, flat_epsilon: 0.25,  # open: idem
              magnitude: amplitude }
  fused:
    plugin: saccade.fusion.weighted_sum
    inputs:
      base: saliency.saliency
      in0: { from: fine_motion_bias.saliency, sync: exact }
    params: { weights: [0.6], names: "fine", combine: add }
  attention:
    plugin: saccade.attention.boxes
    inputs:
      map: fused.fused
      image: { from: camera.image, sync: exact }
    params: { fraction: 0.5, min_area: 4 }                 # open: idem
  decision:
    plugin: saccade.attention.presence
    inputs:
      boxes: attention.objects
      motion: { from: fine_motion.detected, sync: exact }
    params: { keep: all }
  view:
    plugin: saccade.io.overlay
    inputs:
      image: camera.image
      map: { from: fused.fused, sync: exact }
      objects: { from: decision.objects, sync: exact }
    params: { alpha: 0.35, colormap: jet, thickness: 2 }
  video:
    plugin: saccade.io.video_writer
    inputs: { image: view.rendered }
    params: { path: ratajczak2016_video.avi, fourcc: MJPG, fps: 10 }
  boxes_log:
    plugin: saccade.io.jsonl_writer
    trigger: objects
    inputs:
      objects: decision.objects
      vector: { from: decision.present, sync: exact }
    params: { path: ratajczak2016_video.jsonl }
