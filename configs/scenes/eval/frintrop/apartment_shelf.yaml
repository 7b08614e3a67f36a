# System 3 hit-rate evaluation, viewpoint: the apartment's living room, facing the bookshelf and
# the coffee table.
name: frintrop_apartment_shelf
base: ../../apartment.yaml
seed: 48

robot:
  path:
    - {t: 0, at: [3.4, 2.7], yaw_deg: -120}
