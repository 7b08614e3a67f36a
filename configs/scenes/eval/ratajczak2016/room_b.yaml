# Evaluation room B for system 1 (Ratajczak et al. 2016, Table II): a second living room,
# 6.5 x 5.5 m, brick-textured east wall with a TV cabinet, a sofa against the north wall, an
# armchair facing the robot, a bookshelf on the south wall and a floor lamp. The evaluation
# scenes of this folder start from it (`base: room_b.yaml`). The robot stands near the west
# wall facing east; its Xtion sees about +-29 degrees. Schema: docs/scenes.md.
name: room_b
seed: 31
duration: 12

rooms:
  - label: living room
    min: [0, 0]
    max: [6.5, 5.5]
    height: 2.5
    floor: {color: "#b59a78", texture: {kind: noise, color2: "#8a7052", scale: 0.05, contrast: 0.4}}
    ceiling: "#f0eee8"
    walls: {color: "#cfd6dc", texture: {kind: noise, color2: "#98a3ad", scale: 0.05, contrast: 0.4}}
    wall_materials:
      east: {color: "#b9a27f", texture: {kind: brick, color2: "#e0dcd2", scale: 0.25, contrast: 0.5}}

furniture:
  # Sofa against the north wall, seat and backrest.
  - {id: sofa_seat, label: sofa, center: [3.6, 4.95], size: [2.0, 0.8, 0.45],
     material: {color: "#35506b", texture: {kind: noise, color2: "#1f3246", scale: 0.02, contrast: 0.3}}}
  - {id: sofa_back, label: sofa, center: [3.6, 5.4], size: [2.0, 0.2, 0.9],
     material: {color: "#35506b", texture: {kind: noise, color2: "#1f3246", scale: 0.02, contrast: 0.3}}}
  # Armchair facing the robot (its back to the east), about 2.6 m ahead.
  - {id: armchair_seat, label: armchair, center: [3.3, 2.1], size: [0.8, 0.8, 0.45],
     material: {color: "#6b5a3a", texture: {kind: noise, color2: "#45391f", scale: 0.02, contrast: 0.3}}}
  - {id: armchair_back, label: armchair, center: [3.8, 2.1], size: [0.2, 0.8, 0.95],
     material: {color: "#6b5a3a", texture: {kind: noise, color2: "#45391f", scale: 0.02, contrast: 0.3}}}
  # TV on a low cabinet against the east wall.
  - {id: tv_cabinet, label: cabinet, center: [6.3, 2.75], size: [0.4, 1.6, 0.55],
     material: {color: "#2e2a26", texture: {kind: wood, color2: "#1a1714", scale: 0.05}}}
  - {id: tv, label: tv, center: [6.4, 2.75, 0.55], size: [0.08, 1.2, 0.7], material: "#101012"}
  - {id: bookshelf, label: shelf, center: [3.0, 0.2], size: [1.2, 0.35, 1.8],
     material: {color: "#8b6b48", texture: {kind: checker, color2: "#3d6e8f", scale: 0.25, contrast: 0.5}}}
  - {id: lamp, label: lamp, shape: cylinder, center: [6.1, 5.1], size: [0.3, 0.3, 1.6],
     material: "#e8e0c8"}
  - {id: poster, label: poster, center: [6.49, 4.3, 1.4], size: [0.02, 0.8, 0.55], image_face: -x,
     material: {texture: {kind: image, image: ../../textures/poster_abstract.png}}}

lighting:
  ambient: 0.4
  direction: [-0.2, 0.3, -1.0]

room_noise_db: 32

robot:
  path:
    - {t: 0, at: [0.7, 2.75], yaw_deg: 0}            # standing still, facing east
  mounts:
    xtion: {position: [0.05, 0, 1.1], pitch_deg: 8}
    microphones: {position: [0.05, 0, 1.1]}
  microphone_spacing: 0.1475
  ego_noise_db: 40
