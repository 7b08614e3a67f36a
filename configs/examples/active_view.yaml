# Active vision on rejection (Biron et al., gist place recognition, §3.3) closing the loop through
# the simulated pan-tilt camera: the robot walks into the kitchen of apartment_person.yaml with
# the resident standing ahead of it, slightly to the left. Until the place classifier and its
# rejection are wired in, the simulator's truth stands in for the rejection: a view is rejected
# while a person covers at least 15000 px² (5 %) of the 640 × 480 image. active_view then pans
# away from her, 30° per attempt (up to 3), and the camera's command comes back through a
# `delay: 1` edge.
#   saccade run configs/examples/active_view.yaml --out out/active_view
# writes out/active_view/active_view.avi (the camera), status.jsonl (active_view's state,
# attempt and targets per frame) and camera.jsonl (the pan-tilt state). Other strategies:
# --set look.strategy=fixed_pan (pans toward her side: more attempts), or deepest with a laser
# range image on look.scan (docs/nodes/control.md).
saccade: 1
name: active_view
nodes:
  ptu:
    plugin: saccade.drivers.pantilt
    inputs: { command: { from: look.command, delay: 1 } }
    params: { backend: sim, scene: ../scenes/apartment_person.yaml, start: 26, end: 34 }
  # Stand-in rejection: the area of the truth's person boxes (visible ≥ 5 %), as a vector.
  occlusion:
    plugin: saccade.eval.box_overlap
    inputs: { detected: ptu.truth_objects, truth: ptu.truth_objects, image: ptu.image }
    params: { truth_label: person, detected_label: person, min_visibility: 0.05 }
  look:
    plugin: saccade.control.active_view
    inputs: { rejected: occlusion.scores, state: ptu.state, person: ptu.truth_objects }
    params:
      strategy: avoid_person
      step_deg: 30
      max_attempts: 3
      settle_frames: 5
      rejected_element: truth_area
      reject_threshold: 15000
  video:
    plugin: saccade.io.video_writer
    inputs: { image: ptu.image }
    params: { path: active_view.avi, fps: 30 }
  status:
    plugin: saccade.io.jsonl_writer
    inputs: { vector: look.status }
    params: { path: status.jsonl }
  camera:
    plugin: saccade.io.jsonl_writer
    inputs: { vector: ptu.state }
    params: { path: camera.jsonl }
