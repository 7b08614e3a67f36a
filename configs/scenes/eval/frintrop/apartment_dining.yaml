# System 3 hit-rate evaluation, viewpoint: the apartment's dining room, facing the table and
# chairs.
name: frintrop_apartment_dining
base: ../../apartment.yaml
seed: 49

robot:
  path:
    - {t: 0, at: [4.2, 6.1], yaw_deg: 180}
