# System 4: place recognition from gist features with rejection and active vision (the BIRON
# gist place recognition paper, §3; SYSTEMS.md §4). The simulated pan-tilt camera makes the home
# tour of scenes/apartment.yaml (the paper's test tour: four rooms, other places than those
# trained on); every frame:
#   ptu (saccade.drivers.pantilt, 320x240, 10 frames/s)
#    -> gist (saccade.features.gist: only the model's selected features, §3.1)
#    -> places (saccade.classify.adaboost: 4 rooms one-vs-all, 50 rounds, §3.2)
#    -> vote (saccade.filter.majority_vote: the label over windows of 5, 10, 20 frames, the
#       confidence features averaged over the same windows, §3.2-3.3)
#    -> reject (saccade.classify.reject: perceptron c < 0 or threshold margin < t_max, §3.3)
#    -> look (saccade.control.active_view: on rejection up to 3 pans elsewhere, §3.3)
#    -> ptu.command through a `delay: 1` edge (the camera moves from the next frame on).
# Models: models/biron_places.txt (adaboost; gist computes only its `used` features) and
# models/biron_reject.txt (perceptron), both made by tests/systems/biron_places_dataset.py from
# the training tour scenes/apartment_train.yaml (commands and figures: docs/systems.md).
#
#   saccade run configs/biron_places.yaml --out out/biron_places
#
# Outputs (in --out; JSON lines of saccade.io.jsonl_writer, one record per frame, matched by
# `timestamp_ns`; docs/io-plugins.md):
#   frames.jsonl    text: the single frame's room (adaboost's argmax, before vote and rejection)
#   rooms.jsonl     text: the recognized room: the voted room, or `unknown` when rejected
#   decision.jsonl  vector {rejected (1/0), c (perceptron) or margin (threshold)}
#   vote.jsonl      vector {window5, window10, window20 (each window's agreement with its winner),
#                   confidence (the voted room's mean share of the windows)}
#   look.jsonl      vector {state (0 idle, 1 moving, 2 judging, 3 accepted, 4 gave_up), attempt,
#                   target_pan, target_tilt, pan}: active_view per frame
#   commands.jsonl  vector {pan, tilt} (deg): only on frames where active_view moves the camera
#   camera.jsonl    vector {pan, tilt, pan_speed, tilt_speed, moving}: the pan-tilt state
#   truth.jsonl     text: the simulator's truth per frame (JSON: `room`, `people`, poses;
#                   docs/drivers.md)
#   biron_places.avi  the camera's view with the truth's objects in it (furniture and people:
#                   boxes, labels, visibility), where active vision's pans show as the view
#                   turning away; top-left, on black bands: "voted: ROOM" (the vote's room,
#                   before rejection), "frame: ROOM" (the single frame's), "confidence C"
#                   (vote.jsonl's), REJECTED in red on rejected frames, and "state S attempt A
#                   pan P" (look.jsonl's; state 0 idle, 1 moving, 2 judging, 3 accepted,
#                   4 gave_up)
#
# Switches (`--set NODE.PARAM=VALUE`):
#   rejection scheme, the simple one (Table 1's "H < 0": margin below t_max):
#       --set reject.mode=threshold --set reject.model= [--set reject.t_max=0]
#   active vision off (nothing is ever judged rejected by active_view, the camera stays at 0):
#       --set look.reject_threshold=2
#   strategy: --set look.strategy=fixed_pan|avoid_person|deepest (deepest needs a laser scan on
#       look.scan, not wired here); --set look.step_deg=30, look.max_attempts=3,
#       look.settle_frames=5 (still frames before a view is judged), look.home_after_s=3
#       (an accepted view away from pan 0 returns home after this long; 0 = stays)
#   scene (a path given by --set is taken from the working directory, here the repository's):
#       --set ptu.scene=configs/scenes/apartment_person.yaml (a person in front of the robot)
#       or configs/scenes/apartment_rearranged.yaml (furniture moved); a part of the tour:
#       --set ptu.start=26 --set ptu.end=40 (seconds)
#   vote windows: --set vote.windows=[5,10,20]; no vote: --set vote.windows=[1]
# The person input of active_view (avoid_person's side) is the simulator's truth
# (ptu.truth_objects, positions in the camera frame): a stand-in for a people detector, which
# the framework has none of for a single color camera yet.
#
# The interactive training tour (labels from timed utterances, the model trained while the
# robot drives) is configs/examples/teach_places.yaml; the model it saves
# (out/teach_places/places_model.txt) runs here with
#   --set gist.model=out/teach_places/places_model.txt
#   --set places.model=out/teach_places/places_model.txt
#   --set reject.mode=threshold --set reject.model=
# (the perceptron is trained on this file's model's confidence and does not fit another model).
saccade: 1
name: biron_places
mode: replay
threads: 2
nodes:
  ptu:
    plugin: saccade.drivers.pantilt
    inputs: { command: { from: look.command, delay: 1 } }
    params: { backend: sim, scene: scenes/apartment.yaml, fps: 10, width: 320, height: 240 }
  gist:
    plugin: saccade.features.gist
    inputs: { image: ptu.image }
    params: { width: 160, height: 120, model: models/biron_places.txt }
  places:
    plugin: saccade.classify.adaboost
    inputs: { features: gist.features }
    params: { model: models/biron_places.txt }
  vote:
    plugin: saccade.filter.majority_vote
    inputs:
      label: places.label
      confidence: { from: places.confidence, sync: exact }
    params: { windows: [5, 10, 20] }
  reject:
    plugin: saccade.classify.reject
    inputs:
      confidence: vote.mean_confidence
      label: { from: vote.voted, sync: exact }
    params: { mode: perceptron, model: models/biron_reject.txt, reject_label: unknown }
  look:
    plugin: saccade.control.active_view
    inputs:
      rejected: reject.rejection
      state: { from: ptu.state, sync: exact }
      person: { from: ptu.truth_objects, sync: exact }
    params:
      strategy: avoid_person
      step_deg: 30
      max_attempts: 3
      settle_frames: 5
      home_after_s: 3
  view:
    plugin: saccade.io.overlay
    inputs:
      image: ptu.image
      objects: { from: ptu.truth_objects, sync: exact }
      caption: { from: vote.voted, sync: exact }
      caption2: { from: places.label, sync: exact }
      values: { from: vote.agreement, sync: exact }
      values2: { from: reject.rejection, sync: exact }
      values3: { from: look.status, sync: exact }
    params:
      labels: true
      scores: true
      color: [0, 200, 255]
      thickness: 1
      font_scale: 0.4
      caption_prefix: "voted: "
      caption2_prefix: "frame: "
      value_names: "confidence, state, attempt, pan"
      alerts: rejected
      caption_scale: 0.4
  video:
    plugin: saccade.io.video_writer
    inputs: { image: view.rendered }
    params: { path: biron_places.avi, fps: 10 }
  frames_log:
    plugin: saccade.io.jsonl_writer
    inputs: { text: places.label }
    params: { path: frames.jsonl }
  rooms_log:
    plugin: saccade.io.jsonl_writer
    inputs: { text: reject.class }
    params: { path: rooms.jsonl }
  decision_log:
    plugin: saccade.io.jsonl_writer
    inputs: { vector: reject.rejection }
    params: { path: decision.jsonl }
  vote_log:
    plugin: saccade.io.jsonl_writer
    inputs: { vector: vote.agreement }
    params: { path: vote.jsonl }
  look_log:
    plugin: saccade.io.jsonl_writer
    inputs: { vector: look.status }
    params: { path: look.jsonl }
  commands_log:
    plugin: saccade.io.jsonl_writer
    inputs: { vector: look.command }
    params: { path: commands.jsonl }
  camera_log:
    plugin: saccade.io.jsonl_writer
    inputs: { vector: ptu.state }
    params: { path: camera.jsonl }
  truth_log:
    plugin: saccade.io.jsonl_writer
    inputs: { text: ptu.truth }
    params: { path: truth.jsonl }
