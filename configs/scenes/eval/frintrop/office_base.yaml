# Base of the System 3 hit-rate evaluation (tests/systems/frintrop_hitrate_eval.py): the office
# and corridor of configs/scenes/office_corridor.yaml with more objects, so that every
# viewpoint has several truth objects of either kind the paper contrasts (§5.2): ones that pop
# out in depth (a box, a cabinet and a fire extinguisher standing free, a bench) and ones seen
# only in reflectance (a retroreflective sign flat on the floor, as the sign of Fig. 9, and a
# strip of retroreflective tape on a wall). Not a scene of its own: the viewpoint files
# (office_*.yaml, corridor_*.yaml) give the robot's pose.
name: frintrop_office_base
base: ../../office_corridor.yaml
seed: 31

furniture:
  - {id: box, label: box, center: [1.2, 0.6], size: [0.45, 0.35, 0.4], yaw_deg: 15,
     material: {color: "#b08850", reflectance: 0.45}}
  - {id: cabinet, label: cabinet, center: [0.3, 3.3], size: [0.5, 0.9, 1.2],
     material: {color: "#9aa0a6", reflectance: 0.55}}
  - {id: floor_sign, label: sign, center: [2.2, 2.0], size: [0.5, 0.5, 0.01],
     material: {color: "#2a62c9", reflectance: 3.0}}
  - {id: extinguisher, label: extinguisher, shape: cylinder, center: [5.35, 0.4],
     size: [0.18, 0.18, 0.6], material: {color: "#c0201a", reflectance: 0.35}}
  - {id: bench, label: bench, center: [6.85, 0.5], size: [0.4, 1.4, 0.45],
     material: {color: "#5a4632", reflectance: 0.3}}
  - {id: tape, label: sign, center: [7.09, 4.3, 0.9], size: [0.02, 0.6, 0.08], image_face: -x,
     material: {color: "#f0e020", reflectance: 4.0}}
  - {id: plant, label: plant, shape: cylinder, center: [6.7, -2.5], size: [0.45, 0.45, 1.1],
     material: {color: "#2f6b2a", reflectance: 0.4}}

robot:
  path:
    - {t: 0, at: [1.0, 2.3], yaw_deg: 0}
