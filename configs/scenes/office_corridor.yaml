# Office and corridor for system 3 (bimodal laser attention): a SICK 3D scanner on a tilting
# mount, 0.8 m above the floor, in a 5 x 4 m office whose open door leads into a 2 m wide
# corridor (0.1 m further east: the wall between them, see docs/scenes.md). Chairs, a desk, a white rubbish bin among dark chairs (a reflectance and depth
# pop-out), the open door leaf, retroreflective signs (reflectance > 1) and a poster. The robot
# stands still for several scans. Schema: docs/scenes.md.
name: office_corridor
seed: 3
duration: 30

rooms:
  - label: office
    min: [0, 0]
    max: [5, 4]
    height: 2.7
    floor: {color: "#4a4d57", texture: {kind: noise, color2: "#30323a", scale: 0.01, contrast: 0.4}, reflectance: 0.25}
    ceiling: {color: "#efefef", reflectance: 0.8}
    walls: {color: "#d9d6cc", texture: {kind: noise, color2: "#b0aca0", scale: 0.05, contrast: 0.35}, reflectance: 0.6}
    doors:
      # East wall; seen from inside, its left end is the north end: opening y in [1.9, 2.8].
      - {wall: east, offset: 1.2, width: 0.9, height: 2.05, open: true}
  - label: corridor
    min: [5.1, -3]
    max: [7.1, 7]
    height: 2.7
    floor: {color: "#b7b2a6", texture: {kind: checker, color2: "#8f8a7e", scale: 0.5, contrast: 0.3}, reflectance: 0.45}
    ceiling: {color: "#efefef", reflectance: 0.8}
    walls: {color: "#cfd6da", texture: {kind: noise, color2: "#a3acb2", scale: 0.06, contrast: 0.3}, reflectance: 0.55}

furniture:
  - {id: desk, label: desk, center: [3.4, 3.55], size: [1.6, 0.8, 0.74],
     material: {color: "#8b6b4a", texture: {kind: wood, color2: "#5e452d", scale: 0.05}, reflectance: 0.5}}
  - {id: chair1, label: chair, center: [3.6, 2.85], size: [0.5, 0.5, 0.9], yaw_deg: 10,
     material: {color: "#1e1e22", reflectance: 0.08}}
  - {id: chair2, label: chair, center: [2.6, 0.8], size: [0.5, 0.5, 0.9], yaw_deg: 40,
     material: {color: "#1e1e22", reflectance: 0.08}}
  - {id: chair3, label: chair, center: [4.3, 1.1], size: [0.5, 0.5, 0.9], yaw_deg: -20,
     material: {color: "#23232a", reflectance: 0.08}}
  - {id: bin, label: bin, shape: cylinder, center: [3.3, 1.6], size: [0.32, 0.32, 0.45],
     material: {color: "#f5f5f5", reflectance: 0.9}}
  - {id: corridor_bin, label: bin, shape: cylinder, center: [6.8, 5.5], size: [0.3, 0.3, 0.5],
     material: {color: "#3a5f3a", reflectance: 0.3}}
  # The open door leaf, swung into the corridor around its hinge at (5.1, 2.8).
  - {id: door_leaf, label: door, center: [5.57, 2.82], size: [0.9, 0.04, 2.05],
     material: {color: "#a87b4f", texture: {kind: wood, color2: "#7a5533", scale: 0.04}, reflectance: 0.5}}
  # Retroreflective signs: thin boxes on the walls, their face toward the room.
  - {id: exit_sign, label: sign, center: [7.09, 2.35, 1.9], size: [0.02, 0.4, 0.2], image_face: -x,
     material: {texture: {kind: image, image: textures/sign_exit.png}, reflectance: 4.0}}
  - {id: room_sign, label: sign, center: [4.99, 3.35, 1.45], size: [0.02, 0.3, 0.15], image_face: -x,
     material: {texture: {kind: image, image: textures/sign_room.png}, reflectance: 3.0}}
  - {id: warning_sign, label: sign, center: [3.0, 0.01, 1.3], size: [0.3, 0.02, 0.3], image_face: +y,
     material: {texture: {kind: image, image: textures/sign_warning.png}, reflectance: 3.5}}
  # A poster on the north wall (paper: diffuse, not retroreflective).
  - {id: poster, label: poster, center: [1.5, 3.99, 1.1], size: [0.9, 0.02, 0.6], image_face: -y,
     material: {texture: {kind: image, image: textures/poster_abstract.png}, reflectance: 0.7}}

lighting:
  ambient: 0.4
  direction: [0.1, -0.2, -1.0]

room_noise_db: 35

robot:
  path:
    - {t: 0, at: [1.0, 2.3], yaw_deg: 0}               # standing still, facing the door
  mounts:
    sick3d: {position: [0.1, 0, 0.8]}
  ego_noise_db: 42
