# Table II evaluation, room A: one person walks across 1.45 m in front of the robot, from the
# left out of view, stops in view facing the robot, walks on out of view to the right and back
# across. At this distance the person fills the image height (head and feet cut by the frame).
# Silent.
# Idle behaviour on (docs/scenes.md): the default gestures, fidgets, glances and weight shifts.
name: walk_close
base: room_a.yaml
seed: 101
duration: 12

people:
  - id: walker
    idle: true
    height: 1.78
    shirt: {color: "#2f5fa8", texture: {kind: stripes, color2: "#e8e8e8", scale: 0.04, contrast: 0.5}}
    trousers: "#2b2b33"
    path:
      - {t: 0.0, at: [2.3, 4.4], yaw_deg: -90}
      - {t: 0.8, at: [2.3, 4.4]}
      - {t: 3.3, at: [2.3, 2.2]}                     # walks in from the left at about 0.9 m/s
      - {t: 3.8, at: [2.3, 2.2], yaw_deg: 180}       # turns to face the robot
      - {t: 5.5, at: [2.3, 2.2], yaw_deg: 180}
      - {t: 6.0, at: [2.3, 2.2], yaw_deg: -90}
      - {t: 7.6, at: [2.3, 0.7]}                     # out of view to the right
      - {t: 7.9, at: [2.3, 0.7], yaw_deg: 0}         # turns round (in two halves)
      - {t: 8.2, at: [2.3, 0.7], yaw_deg: 90}
      - {t: 11.6, at: [2.3, 3.8]}                    # and back across
    head:
      - {t: 0, yaw_deg: 0}
      - {t: 3.3, yaw_deg: 0}
      - {t: 3.9, look_at: robot}
      - {t: 5.5, look_at: robot}
      - {t: 6.0, yaw_deg: 0}
