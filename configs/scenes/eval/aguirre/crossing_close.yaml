# Two people in alike clothes crossing close behind one another, for the tracking evaluation of
# system 2 (Aguirre et al. §2; tests/systems/aguirre_tracking_eval.py): the hall, camera and
# robot of crossing.yaml (the same folder). Where crossing.yaml's walkers are 0.9 m apart in
# depth and dressed differently, here they are 0.6 m apart and wear the same grey shirt, so
# that the torso colour cannot tell them apart and only the position (the Kalman prediction)
# can. Both stay within 20 degrees of the optical axis, where stereo gives depth (see
# crossing.yaml). Schema: docs/scenes.md.
#
# The robot stands at (2, 5) facing +x (left = +y); the camera is 0.1 m before its centre.
#   eva  2.5 m ahead, walks right to left (y 4.4 -> 5.9) at 1-4.5 s, back at 7-10.5 s,
#        looking at the robot (frontal, class A);
#   fin  3.1 m ahead, walks left to right (y 6.1 -> 4.3) at 1-4.5 s, back at 7-10.5 s,
#        looking at the robot (class A).
# eva and fin cross (eva in front, hiding fin) at about 2.8 s and 8.7 s; at 0-1 s and 4.5-7 s
# they stand at least 1.7 m apart.
name: crossing_close
seed: 8
duration: 12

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

people:
  - id: eva
    height: 1.70
    hair: "#2a1a10"
    shirt: {color: "#7a7a7a", texture: {kind: noise, color2: "#5a5a5a", scale: 0.03, contrast: 0.4}}
    trousers: "#22252e"
    path:
      - {t: 0, at: [4.6, 4.4], yaw_deg: 90}
      - {t: 1.0, at: [4.6, 4.4]}
      - {t: 4.5, at: [4.6, 5.9]}
      - {t: 7.0, at: [4.6, 5.9]}
      - {t: 10.5, at: [4.6, 4.4]}
    head:
      - {t: 0, look_at: robot}
  - id: fin
    height: 1.78
    hair: "#3a2614"
    shirt: {color: "#7a7a7a", texture: {kind: noise, color2: "#5a5a5a", scale: 0.03, contrast: 0.4}}
    trousers: "#22252e"
    path:
      - {t: 0, at: [5.2, 6.1], yaw_deg: -90}
      - {t: 1.0, at: [5.2, 6.1]}
      - {t: 4.5, at: [5.2, 4.3]}
      - {t: 7.0, at: [5.2, 4.3]}
      - {t: 10.5, at: [5.2, 6.1]}
    head:
      - {t: 0, look_at: robot}

room_noise_db: 38

robot:
  path:
    - {t: 0, at: [2, 5], yaw_deg: 0}
  mounts:
    pantilt: {position: [0.1, 0, 1.2]}
    bumblebee: {position: [0.1, 0, 1.2]}
