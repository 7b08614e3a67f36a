# System 3 hit-rate evaluation, viewpoint: the corridor from its north end, looking south (bin,
# tape, exit sign, door leaf, bench, plant).
name: frintrop_corridor_south
base: office_base.yaml
seed: 46

robot:
  path:
    - {t: 0, at: [6.1, 6.3], yaw_deg: -90}
