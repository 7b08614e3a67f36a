# The situations of Fig. 4 of Aguirre et al. (§4): one person in front of the robot at three
# distances, at each holding three head poses, for tests/systems/aguirre_fig4_test.py. The hall
# (without its far pillars and the plant), the Bumblebee and the robot of
# configs/scenes/approach.yaml. Schema: docs/scenes.md.
#
# The robot stands at (2, 5) facing +x; the camera is 0.1 m before its centre. The person stands
# straight ahead (angle 0) facing the robot at 1.5 m (near), 2.5 m (medium) and 4.0 m (far) from
# the robot's centre; the tracker sees the front of the body, about 0.15 m nearer.
#   0-1.5 s      near, looking at the robot: a face starts the track (the paper's tracker, too,
#                starts a person only once a face was seen; near, the face cascade finds it
#                at once, at 4 m only now and then)
#   then at each distance, 3 s per pose after a 0.4 s head turn, in the order of Fig. 4's
#   columns: looking away (70 degrees past the robot, class C), slightly turned (27 degrees,
#   class B: 15-40), frontal (looking at it, class A); the pose holds are
#     near    C 1.9-4.9    B 5.3-8.3    A 8.7-11.7
#     medium  C 15.1-18.1  B 18.5-21.5  A 21.9-24.9
#     far     C 29.0-32.0  B 32.4-35.4  A 35.8-38.8
#   11.7-14.7 s and 24.9-28.6 s: turns round (0.8 s), walks 1.0 m and 1.5 m away from the robot
#   looking ahead, turns back (0.8 s); the tracker follows on the plan view, without faces.
name: fig4
seed: 4
duration: 39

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
  - id: eli
    height: 1.76
    hair: "#4a3020"
    shirt: {color: "#3060c0", texture: {kind: noise, color2: "#183060", scale: 0.03, contrast: 0.5}}
    trousers: "#2b2b2b"
    path:
      - {t: 0, at: [3.5, 5.0], yaw_deg: 180}
      # near -> medium
      - {t: 11.7, at: [3.5, 5.0], yaw_deg: 180}
      - {t: 12.1, at: [3.5, 5.0], yaw_deg: 90}
      - {t: 12.5, at: [3.5, 5.0], yaw_deg: 0}
      - {t: 13.9, at: [4.5, 5.0], yaw_deg: 0}
      - {t: 14.3, at: [4.5, 5.0], yaw_deg: -90}
      - {t: 14.7, at: [4.5, 5.0], yaw_deg: -180}
      # medium -> far
      - {t: 24.9, at: [4.5, 5.0], yaw_deg: -180}
      - {t: 25.3, at: [4.5, 5.0], yaw_deg: -270}
      - {t: 25.7, at: [4.5, 5.0], yaw_deg: -360}
      - {t: 27.8, at: [6.0, 5.0], yaw_deg: -360}
      - {t: 28.2, at: [6.0, 5.0], yaw_deg: -450}
      - {t: 28.6, at: [6.0, 5.0], yaw_deg: -540}
    head:
      - {t: 0, look_at: robot}
      # near
      - {t: 1.5, look_at: robot}
      - {t: 1.9, look_at: robot, yaw_deg: 70}
      - {t: 4.9, look_at: robot, yaw_deg: 70}
      - {t: 5.3, look_at: robot, yaw_deg: 27}
      - {t: 8.3, look_at: robot, yaw_deg: 27}
      - {t: 8.7, look_at: robot}
      - {t: 11.7, look_at: robot}
      - {t: 11.9, yaw_deg: 0}
      # medium
      - {t: 14.7, yaw_deg: 0}
      - {t: 15.1, look_at: robot, yaw_deg: 70}
      - {t: 18.1, look_at: robot, yaw_deg: 70}
      - {t: 18.5, look_at: robot, yaw_deg: 27}
      - {t: 21.5, look_at: robot, yaw_deg: 27}
      - {t: 21.9, look_at: robot}
      - {t: 24.9, look_at: robot}
      - {t: 25.1, yaw_deg: 0}
      # far
      - {t: 28.6, yaw_deg: 0}
      - {t: 29.0, look_at: robot, yaw_deg: 70}
      - {t: 32.0, look_at: robot, yaw_deg: 70}
      - {t: 32.4, look_at: robot, yaw_deg: 27}
      - {t: 35.4, look_at: robot, yaw_deg: 27}
      - {t: 35.8, look_at: robot}

room_noise_db: 38

robot:
  path:
    - {t: 0, at: [2, 5], yaw_deg: 0}
  mounts:
    pantilt: {position: [0.1, 0, 1.2]}
    bumblebee: {position: [0.1, 0, 1.2]}
