# System 2: fuzzy interest detection with SVM head pose of
# E. Aguirre, M. Garcia-Silvente, R. Paul, R. Munoz-Salinas, "A fuzzy system for interest
# visual detection based on support vector machine" (§2 people detection and tracking, §3 head
# pose and the fuzzy interest system), as a graph of generic nodes.
# Every value the paper gives is used as given; every value it leaves open is marked "open:"
# with the reason for the choice.
#
#   §2     stereo at 320x240 -> robot-frame points -> plan-view occupancy map -> closing,
#          connected cells, human-like objects (area, theta_occ, head test) -> a face in the
#          head region confirms a person -> Kalman + Hungarian tracking on position and the
#          colour of the chest 40 cm below the head top, colour model updated over time
#   §3.1   head region of each tracked person -> 48x40 gray -> first 50 principal components
#          -> SVM head pose A (frontal), B (slightly turned), C (looking away)
#   Eq. 1  HP(t) = alpha HP(t-1) + (1 - alpha) SvmOut_t, alpha = 0.3, A = 1, B = 0.5, C = 0
#   §3.2   Mamdani system Distance, Angle, Attention -> Interest (configs/rules/interest.fll:
#          Table 1 and the 27 rules, minimum implication, centroid), on each track's distance
#          and angle (of its filtered position, from the robot's centre) and its attention
#
# Head-pose model: configs/models/aguirre_pca.yml + aguirre_headpose.svm, trained by
# `saccade train` on head crops of simulated people (tests/systems/aguirre_heads_dataset.py;
# docs/systems.md §2 gives the commands and the held-out figures).
#
# Outputs (relative paths: `--out DIR` puts them in DIR):
#   aguirre_interest.avi          the left image with each tracked person's head region (box,
#                                 orange) and refined head ellipse (green) labelled with the
#                                 track id, the head-pose class and its SVM vote share
#                                 ("#2 A 1.00"), and beside it bars of the attention HP(t) and
#                                 the interest, 0-1
#   aguirre_interest.jsonl        per frame with tracked people one "objects" record: each
#                                 person's id, position (x forward, y left on the floor from
#                                 the robot's centre, m; z = head top), head box, label = the
#                                 head-pose class, score = its share of the SVM votes,
#                                 attributes vx, vy, missed, distance (m), angle (deg,
#                                 + = left), attention HP(t) and interest
#   aguirre_candidates.jsonl      per frame the human-like objects with their face test and
#                                 their attributes distance (m) and angle (deg, + = left)
#
# Run on the simulated approach scene (configs/scenes/approach.yaml, 30 s, four people):
#   saccade run configs/aguirre_interest.yaml --out out/aguirre
#   saccade run configs/aguirre_interest.yaml --out out/aguirre --set camera.end=5   (5 s)
# Run on recordings (what configs/examples/sim_record_bumblebee.yaml writes: left/ and right/
# folders of rectified image pairs; `--set camera.video=FILE` for one side-by-side video):
#   saccade run configs/aguirre_interest.yaml --out out/aguirre-rec \
#     --set camera.backend=file --set camera.left=rec/recording/bumblebee/left \
#     --set camera.right=rec/recording/bumblebee/right
# (paths given with --set are relative to the current directory). Without a calibration the
# reprojection takes the images' intrinsics and the Bumblebee2's 12 cm baseline; a recording's
# OpenCV stereo calibration (its Q) is given with --set points.calibration=FILE.
saccade: 1
name: aguirre_interest
mode: replay
threads: 1
nodes:
  # The Bumblebee2 on the robot, 320x240 as in the paper's experiments (§4).
  camera:
    plugin: saccade.drivers.bumblebee
    # open: the frame rate; the paper's system runs at about 30 Hz, so 30 frames a second.
    params: { backend: sim, scene: scenes/approach.yaml, resolution: 320x240, fps: 30 }

  # §2: stereo matching. The paper says only "sub-pixel interpolation" (§4); SGBM gives
  # disparities in 1/16 px.
  # open: the matcher and its params: OpenCV's SGBM with the node's defaults (48 disparities:
  # people from 0.63 m; block 5), which the plan-view tests use on this scene. The images are
  # padded on the left before matching (pad_left), so the 48 left columns, which SGBM leaves
  # without disparity, get the disparities they can have: a person there is seen whole (the
  # approach scene's ben, 25 deg left, was never confirmed without it; docs/systems.md).
  disparity:
    plugin: saccade.stereo.disparity
    inputs: { left: camera.left, right: { from: camera.right, sync: exact } }
    params: { algorithm: sgbm, pad_left: true }

  # §2: "translated to a robot reference system, placed at the center of the robot at ground
  # level in the direction of the heading"; the scene's mount is 1.2 m up, 0.1 m forward.
  points:
    plugin: saccade.stereo.reproject
    inputs: { disparity: disparity.disparity }
    params: { height: 1.2, offset: [0.1, 0] }

  # §2: plan-view occupancy map O (Harville 2004).
  # open: cell size 5 cm, a grid 8 m forward and +-4 m to the sides, points 0.3-2.4 m above
  # the floor, occupancy weighted by each point's area: the node's defaults, chosen for a
  # person's width (about ten cells) and the stereo range at 320x240.
  plan:
    plugin: saccade.people.plan_view
    inputs: { points: points.points, camera: { from: points.camera, sync: exact } }
    params: { cell_size: 0.05, x_range: [0, 8], y_range: [-4, 4], height_band: [0.3, 2.4] }

  # §2: closing, connected cells, human-like objects by area, theta_occ and a flexible head
  # test, with the image region where the head should be.
  # open: theta_occ = 0.15 m^2 (a person in full view shows 0.5-0.7 m^2, a quarter of that
  # partly occluded), area 0.015-1 m^2, height 1-2.2 m, closing 3 cells: the node's defaults,
  # measured on this scene (docs/nodes/people.md: recall 0.90, precision 1).
  candidates:
    plugin: saccade.people.candidates
    inputs:
      occupancy: plan.occupancy
      height: { from: plan.height, sync: exact }
      grid: { from: plan.grid, sync: exact }
      camera: { from: points.camera, sync: exact }
    params: { min_occupancy: 0.15 }

  # §2: a face in the head region confirms a person (Viola-Jones, OpenCV's frontal face
  # cascade from Debian's opencv-data, as the paper used OpenCV's).
  # open: the region is widened by 20 % and scaled up to 96 px, without which faces are found
  # only up to about 1 m at 320x240 (docs/nodes/detect.md). 96 rather than the node's 64: on
  # the approach and crossing scenes (tests/systems/aguirre_detection_eval.py --full) it
  # doubles the people confirmed (recall 0.13 -> 0.27 and 0.22 -> 0.54), precision 1 either way.
  # Faces fill about half of the widened region's width, so windows below 0.35 of it are not
  # searched: 28 % less time per frame with 3 people, the same people confirmed but for 5 of
  # 1140 frames of the crossing scene (docs/nodes/detect.md).
  faces:
    plugin: saccade.detect.cascade
    inputs: { image: camera.left, candidates: { from: candidates.objects, sync: exact } }
    params: { keep: all, margin: 0.2, min_region: 96, face_size: [0.35, 1] }

  # §2: Kalman prediction, Hungarian assignment on position and the torso colour 40 cm below
  # the head top, colour model updated over time; a track starts once a face confirmed it.
  # open: 3 frames to confirm, 5 missed frames to delete (0.17 s at 30 Hz), colour update rate
  # 0.1: the node's defaults.
  tracker:
    plugin: saccade.track.people
    inputs:
      detections: faces.objects
      image: { from: camera.left, sync: exact }
    params: { torso_offset: 0.4, confirm_hits: 3, max_misses: 5, update_rate: 0.1 }

  # §3.1: the head region of each tracked person, 48x40 gray (width x height).
  # open: the head ellipse refined by the gradient along its perimeter (Birchfield 1998), the
  # usual head tracker of the authors' group.
  heads:
    plugin: saccade.people.head_crop
    inputs: { people: tracker.tracks, image: { from: camera.left, sync: exact } }
    params: { width: 48, height: 40 }

  # §3.1: the first 50 principal components.
  pca:
    plugin: saccade.classify.pca
    inputs: { image: heads.crops, objects: { from: heads.objects, sync: exact } }
    params: { model: models/aguirre_pca.yml, components: 50 }

  # §3.1: SVM head pose A / B / C. The kernel and its params are in the model file.
  # open: the kernel and its params; RBF, C = 4, gamma = 1e-6 (pixel values 0-255), trained
  # on 15 of 22 simulated people (docs/systems.md §2).
  head_pose:
    plugin: saccade.classify.svm
    inputs: { features: pca.projection, objects: { from: heads.objects, sync: exact } }
    params: { model: models/aguirre_headpose.svm }

  # Eq. 1: attention HP(t), alpha = 0.3, A = 1, B = 0.5, C = 0.
  # open: HP before a person's first observation; their first class (start: first).
  attention:
    plugin: saccade.filter.smooth
    inputs: { objects: head_pose.labeled }
    params: { alpha: 0.3, from: label, classes: "A=1, B=0.5, C=0", output: attention }

  # §3.2: interest from the track's distance and angle and the attention HP(t).
  interest:
    plugin: saccade.fuzzy.engine
    inputs: { objects: attention.smoothed }
    params: { rules: rules/interest.fll, inputs: "Distance=distance, Angle=angle,
              Attention=attention", outputs: "Interest=interest" }

  # Outputs.
  # The tracker's head region as a box, without text: the ellipse's text below says who it is.
  view_tracks:
    plugin: saccade.io.overlay
    inputs: { image: camera.left, objects: { from: tracker.tracks, sync: exact } }
    params: { shape: box, color: [0, 200, 255], thickness: 1, labels: false, scores: false }
  # The refined head ellipse with "#id class share" above it and the attention and interest
  # bars beside it (both 0-1); small font and bars for 320x240.
  view:
    plugin: saccade.io.overlay
    inputs: { image: view_tracks.rendered, objects: { from: interest.rated, sync: exact } }
    params: { shape: ellipse, color: [0, 255, 0], thickness: 1, ids: true, labels: true,
              scores: true, font_scale: 0.35, bars: "attention, interest", bar_range: [0, 1],
              bar_length: 30, bar_height: 3 }
  video:
    plugin: saccade.io.video_writer
    inputs: { image: view.rendered }
    params: { path: aguirre_interest.avi, fourcc: MJPG, fps: 30 }
  people_log:
    plugin: saccade.io.jsonl_writer
    inputs: { objects: interest.rated }
    params: { path: aguirre_interest.jsonl }
  candidates_log:
    plugin: saccade.io.jsonl_writer
    inputs: { objects: faces.objects }
    params: { path: aguirre_candidates.jsonl }
