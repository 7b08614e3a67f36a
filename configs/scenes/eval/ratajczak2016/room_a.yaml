# Evaluation room A for system 1 (Ratajczak et al. 2016, Table II): the 6 x 5 m living room of
# ../../living_room.yaml without its people, the robot facing east. The evaluation scenes of
# this folder start from it (`base: room_a.yaml`) and add people, speech and light changes.
# The Xtion sees 58 x 45 degrees from 1.1 m, pitched 8 degrees down: a person is in view between
# about +-29 degrees, the whole body from about 2.5 m on. Schema: docs/scenes.md.
name: room_a
seed: 21
duration: 12

rooms:
  - label: living room
    min: [0, 0]
    max: [6, 5]
    height: 2.6
    floor: {color: "#9a6b43", texture: {kind: wood, color2: "#6e4427", scale: 0.12, contrast: 0.5}}
    ceiling: "#f2f0ea"
    walls: {color: "#d8cbb0", texture: {kind: noise, color2: "#a89878", scale: 0.04, contrast: 0.45}}
    wall_materials:
      north: {color: "#f4f4f2"}
      south: {color: "#c9d3c0", texture: {kind: stripes, color2: "#9fae95", scale: 0.08, contrast: 0.4}}

furniture:
  - {id: sofa_seat, label: sofa, center: [5.45, 2.8], size: [0.9, 2.0, 0.45],
     material: {color: "#5a2e2a", texture: {kind: noise, color2: "#3b1c1a", scale: 0.02, contrast: 0.3}}}
  - {id: sofa_back, label: sofa, center: [5.85, 2.8], size: [0.2, 2.0, 0.9],
     material: {color: "#5a2e2a", texture: {kind: noise, color2: "#3b1c1a", scale: 0.02, contrast: 0.3}}}
  - {id: table, label: table, center: [4.3, 2.2], size: [0.9, 0.5, 0.4],
     material: {color: "#7b5434", texture: {kind: wood, color2: "#4f331d", scale: 0.06}}}
  - {id: shelf, label: shelf, center: [5.8, 4.5], size: [0.35, 0.9, 1.9],
     material: {color: "#3f3f46", texture: {kind: checker, color2: "#b8a27c", scale: 0.3, contrast: 0.6}}}
  - {id: plant_pot, label: plant, shape: cylinder, center: [5.5, 1.3], size: [0.4, 0.4, 0.4],
     material: "#8a4b2a"}
  - {id: plant, label: plant, shape: cylinder, center: [5.5, 1.3, 0.4], size: [0.7, 0.7, 0.9],
     material: {color: "#2f6b2a", texture: {kind: noise, color2: "#163d12", scale: 0.03, contrast: 0.7}}}
  - {id: poster, label: poster, center: [5.99, 3.1, 1.2], size: [0.02, 0.6, 0.8], image_face: -x,
     material: {texture: {kind: image, image: ../../textures/poster_mountains.png}}}

lighting:
  ambient: 0.35
  direction: [0.3, 0.2, -1.0]

room_noise_db: 30

robot:
  path:
    - {t: 0, at: [0.8, 2.5], yaw_deg: 0}             # standing still, facing east
  mounts:
    xtion: {position: [0.05, 0, 1.1], pitch_deg: 8}
    microphones: {position: [0.05, 0, 1.1]}
  microphone_spacing: 0.1475
  ego_noise_db: 40
