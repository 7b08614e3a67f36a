# Table II evaluation, room A: one person stands 2.5 m in front of the robot, facing it, and
# does not move or speak for the whole clip: no motion and no sound, so the decision rule
# ("present if fine motion or sound") cannot find this person; only saliency and depth can.
# No idle behaviour either: this person holds perfectly still on purpose (the other scenes'
# people have it; ../ratajczak2016_active/ gives this one too).
name: stand_still
base: room_a.yaml
seed: 107
duration: 10

people:
  - id: stander
    height: 1.75
    hair: "#2a1a10"
    shirt: {color: "#c23b3b", texture: {kind: checker, color2: "#f0e6d8", scale: 0.05, contrast: 0.4}}
    trousers: "#2b2b33"
    path:
      - {t: 0, at: [3.3, 2.7], yaw_deg: 180}
    head:
      - {t: 0, look_at: robot}
