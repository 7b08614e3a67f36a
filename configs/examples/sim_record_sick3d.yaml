# Records simulated scans of the SICK 3D scanner in the office and corridor: each scan as an
# organized PCD file (x y z intensity = reflectance, 361 × 210, binary) and the truth as JSON
# lines, the formats the scanner's `file` backend reads.
#   saccade run configs/examples/sim_record_sick3d.yaml --out /tmp/rec
# writes /tmp/rec/recording/sick3d/scan_*.pcd and truth.jsonl; sim_replay_sick3d.yaml plays them.
saccade: 1
name: sim_record_sick3d
nodes:
  laser:
    plugin: saccade.drivers.sick3d
    params: { backend: sim, scene: ../scenes/office_corridor.yaml, points: "361", slices: "210",
              scan_time: 2.0, end: 6 }
  scans:
    plugin: saccade.io.pcd_writer
    inputs: { points: laser.points }
    params: { path: "recording/sick3d/scan_{index:06}.pcd", encoding: binary }
  truth:
    plugin: saccade.io.jsonl_writer
    inputs: { text: laser.truth }
    params: { path: recording/sick3d/truth.jsonl }
