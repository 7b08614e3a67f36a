# System 3 hit-rate evaluation, viewpoint: the apartment's kitchen, facing the counters and the
# table.
name: frintrop_apartment_kitchen
base: ../../apartment.yaml
seed: 50

robot:
  path:
    - {t: 0, at: [8.2, 4.5], yaw_deg: 45}
