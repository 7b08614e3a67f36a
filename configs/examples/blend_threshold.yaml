# A small graph of first-party plugins: the bundled scene replayed as a 30 FPS stream, its
# running reference image (temporal blend), and a mask of its bright regions written as PNGs.
#   saccade check configs/examples/blend_threshold.yaml
#   saccade run configs/examples/blend_threshold.yaml --frames 30 --out out/blend_threshold
saccade: 1
name: blend_threshold
mode: replay
threads: 2
nodes:
  camera:
    plugin: saccade.io.image_sequence_source
    params: { path: ../data/scene.png, fps: 30, loop: true, format: bgr8 }
  reference:
    plugin: saccade.image.temporal_blend
    inputs: { image: camera.image }
    params: { alpha: 0.8, grayscale: true }
  mask:
    plugin: saccade.image.threshold
    inputs: { image: reference.reference }
    params: { mode: relative, fraction: 0.75, output: binary }
  writer:
    plugin: saccade.io.image_writer
    inputs: { image: mask.thresholded }
    params: { path: "mask_{seq:04}.png" }
