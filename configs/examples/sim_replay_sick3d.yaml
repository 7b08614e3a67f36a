# Plays back a recording of sim_record_sick3d.yaml through the scanner's `file` backend: range
# (|x, y, z|), reflectance (the intensity field), the organized points and the truth, with the
# recorded timestamps. Paths are relative to this file; for a recording made with --out DIR:
#   saccade run configs/examples/sim_replay_sick3d.yaml --out /tmp/replay \
#     --set laser.pcd=DIR/recording/sick3d --set laser.truth=DIR/recording/sick3d/truth.jsonl
# The range images are written as 32-bit TIFFs to replay/range_*.tiff.
saccade: 1
name: sim_replay_sick3d
nodes:
  laser:
    plugin: saccade.drivers.sick3d
    params: { backend: file, points: "361", slices: "210", scan_time: 2.0,
              pcd: recording/sick3d, truth: recording/sick3d/truth.jsonl }
  range:
    plugin: saccade.io.image_writer
    inputs: { image: laser.range }
    params: { path: "replay/range_{index:06}.tiff" }
