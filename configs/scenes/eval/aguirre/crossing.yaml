# People crossing in front of the robot, for the detection and tracking evaluation of system 2
# (Aguirre et al. §2; tests/systems/aguirre_detection_eval.py, aguirre_tracking_eval.py): the
# hall, the Bumblebee and the robot of configs/scenes/approach.yaml; three people within the
# part of the camera's view where stereo gives depth at 2.2-3.9 m from the camera (SGBM's 48
# disparities leave the left image's first 48 columns without depth: nothing more than 24.5
# degrees left of the optical axis reaches the plan view; everyone here stays within 20
# degrees). Schema: docs/scenes.md.
#
# The robot stands at (2, 5) facing +x (left = +y); the camera is 0.1 m before its centre.
#   amy  2.2 m ahead, walks right to left (y 4.1 -> 5.8) at 1.5-5 s, back at 8-11.5 s,
#        looking at the robot (frontal, class A);
#   bo   3.1 m ahead, walks left to right (y 6.1 -> 3.9) at 1.5-5 s, back at 8-11.5 s,
#        looking 20 degrees past the robot (slightly turned, class B);
#   cai  stands 3.9 m ahead, 7 degrees left, looking at the robot (class A).
# amy and bo cross (amy in front, hiding bo) at about 3.3 s and 9.8 s, both pass in front of
# cai; at 0-1.5 s and 5-8 s everyone stands at least 0.9 m from everyone else.
name: crossing
seed: 7
duration: 14

rooms:
  - label: hall
    min: [0, 0]
    max: [14, 10]
    height: 3.5
    floor: {color: "#8c8a84", texture: {kind: noise, color2: "#5f5d58", scale: 0.03, contrast: 0.5}}
    ceiling: "#e8e8e4"
    walls: {color: "#c8c0b0", texture: {kind: noise, color2: "#8e8676", scale: 0.05, contrast: 0.5}}
    wall_materials:
      east: {color: "#b9a27f", texture: {kind: brick, color2: "#e0dcd2", scale: 0.25, contrast: 0.6}}

furniture:
  - {id: pillar1, label: pillar, shape: cylinder, center: [8.5, 2.5], size: [0.5, 0.5, 3.5],
     material: {color: "#bdb8ad", texture: {kind: stripes, color2: "#77736b", scale: 0.1}}}
  - {id: pillar2, label: pillar, shape: cylinder, center: [8.5, 7.5], size: [0.5, 0.5, 3.5],
     material: {color: "#bdb8ad", texture: {kind: stripes, color2: "#77736b", scale: 0.1}}}
  - {id: bench, label: bench, center: [11, 5], size: [2.0, 0.5, 0.45],
     material: {color: "#6b4a2e", texture: {kind: wood, color2: "#42301c", scale: 0.05}}}
  - {id: poster, label: poster, center: [13.99, 5.0, 1.3], size: [0.02, 0.9, 0.6], image_face: -x,
     material: {texture: {kind: image, image: ../../textures/poster_abstract.png}}}

people:
  - id: amy
    height: 1.68
    hair: "#2a1a10"
    shirt: {color: "#d0413c", texture: {kind: checker, color2: "#f0e6d8", scale: 0.05, contrast: 0.5}}
    trousers: "#22252e"
    path:
      - {t: 0, at: [4.3, 4.1], yaw_deg: 90}
      - {t: 1.5, at: [4.3, 4.1]}
      - {t: 5.0, at: [4.3, 5.8]}
      - {t: 8.0, at: [4.3, 5.8]}
      - {t: 11.5, at: [4.3, 4.1]}
    head:
      - {t: 0, look_at: robot}
  - id: bo
    height: 1.82
    shoulder_width: 0.5
    hair: "#c9a66b"
    shirt: {color: "#2e7d4f", texture: {kind: stripes, color2: "#10301e", scale: 0.03, contrast: 0.6}}
    trousers: "#4a3b2a"
    path:
      - {t: 0, at: [5.2, 6.1], yaw_deg: -90}
      - {t: 1.5, at: [5.2, 6.1]}
      - {t: 5.0, at: [5.2, 3.9]}
      - {t: 8.0, at: [5.2, 3.9]}
      - {t: 11.5, at: [5.2, 6.1]}
    head:
      - {t: 0, look_at: robot, yaw_deg: 20}
  - id: cai
    height: 1.74
    head_width: 0.15
    hair: "#0e0e10"
    shirt: "#f2c230"
    trousers: "#1f2f4f"
    path:
      - {t: 0, at: [6.0, 5.5], yaw_deg: 180}
    head:
      - {t: 0, look_at: robot}

room_noise_db: 38

robot:
  path:
    - {t: 0, at: [2, 5], yaw_deg: 0}
  mounts:
    pantilt: {position: [0.1, 0, 1.2]}
    bumblebee: {position: [0.1, 0, 1.2]}
