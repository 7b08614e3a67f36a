# Table II evaluation, room B: a person talks to the robot from outside the camera's view
# (58 degrees to its left, 2.2 m away), then walks into view, stops 2.3 m in front of it facing
# it and talks again. The first utterance is heard but not seen.
# Idle behaviour on (docs/scenes.md): the default gestures, fidgets, glances and weight shifts.
name: offscreen_enter
base: room_b.yaml
seed: 104
duration: 14

people:
  - id: speaker
    idle: true
    height: 1.82
    shoulder_width: 0.5
    hair: "#c9a66b"
    shirt: {color: "#6a4c93", texture: {kind: noise, color2: "#3a2a53", scale: 0.02, contrast: 0.4}}
    trousers: "#4a3b2a"
    path:
      - {t: 0, at: [1.9, 4.6], yaw_deg: -120}        # off-screen on the left, turned to the robot
      - {t: 5.0, at: [1.9, 4.6], yaw_deg: -120}
      - {t: 5.4, at: [1.9, 4.6], yaw_deg: -40}
      - {t: 7.8, at: [3.0, 3.3]}                     # walks into view
      - {t: 8.4, at: [3.0, 3.3], yaw_deg: 180}
    head:
      - {t: 0, look_at: robot}
      - {t: 5.0, look_at: robot}
      - {t: 5.4, yaw_deg: 0}
      - {t: 7.8, yaw_deg: 0}
      - {t: 8.4, look_at: robot}
    voice: {espeak: en, pitch: 40, speed: 160, level_db: 62}
    speech:
      - {start: 0.5, end: 4.8, text: "Robot, are you there? I am over here, next to the door."}
      - {start: 9.0, end: 13.5, text: "There you are. Can you follow me to the kitchen please?"}
