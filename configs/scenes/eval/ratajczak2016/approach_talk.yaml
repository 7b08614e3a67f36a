# Table II evaluation, room A: a person comes from the far corner (3.7 m, in view) toward the
# robot, stops 1.4 m in front of it and talks to it, then steps aside to the left out of view.
# Idle behaviour on (docs/scenes.md): the default gestures, fidgets, glances and weight shifts.
name: approach_talk
base: room_a.yaml
seed: 108
duration: 13

people:
  - id: visitor
    idle: true
    height: 1.68
    hair: "#0e0e10"
    shirt: {color: "#e07b39", texture: {kind: noise, color2: "#a04a18", scale: 0.03, contrast: 0.4}}
    trousers: "#22252e"
    path:
      - {t: 0, at: [4.3, 3.9], yaw_deg: -160}
      - {t: 0.5, at: [4.3, 3.9]}
      - {t: 2.5, at: [3.4, 3.0]}
      - {t: 5.0, at: [2.25, 2.5]}
      - {t: 5.6, at: [2.25, 2.5], yaw_deg: 180}
      - {t: 10.0, at: [2.25, 2.5], yaw_deg: 180}
      - {t: 10.4, at: [2.25, 2.5], yaw_deg: 90}
      - {t: 12.4, at: [2.25, 4.3]}
    head:
      - {t: 0, yaw_deg: 0}
      - {t: 4.5, yaw_deg: 0}
      - {t: 5.2, look_at: robot}
      - {t: 10.0, look_at: robot}
      - {t: 10.4, yaw_deg: 0}
    voice: {espeak: en+f4, pitch: 55, speed: 165, level_db: 60}
    speech:
      - {start: 5.5, end: 9.8, text: "Hi, I brought you a new battery. Shall I put it on the shelf?"}
