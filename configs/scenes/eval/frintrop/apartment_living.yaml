# System 3 hit-rate evaluation, viewpoint: the apartment's living room, facing the sofa
# (configs/scenes/apartment.yaml).
name: frintrop_apartment_living
base: ../../apartment.yaml
seed: 47

robot:
  path:
    - {t: 0, at: [3.0, 2.2], yaw_deg: 135}
