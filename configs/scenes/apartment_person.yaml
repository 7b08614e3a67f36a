# The apartment of apartment.yaml with a person in front of the robot at several places along
# the tour (system 4 with people: the view is partly blocked, and the place must still be
# recognized or rejected). Everything else is inherited through `base:`. The person waits in
# the living room, goes ahead into the kitchen and waits there facing the robot, says which
# room this is, and after the robot has left walks back to the living room to meet it at the
# end of the tour. Schema: docs/scenes.md.
base: apartment.yaml
name: apartment_person
seed: 6

people:
  - id: resident
    height: 1.70
    hair: "#3a2616"
    shirt: {color: "#c8553d", texture: {kind: stripes, color2: "#f2e8cf", scale: 0.05, contrast: 0.5}}
    trousers: "#2d3142"
    path:
      - {t: 0, at: [3.0, 3.6], yaw_deg: -90}     # living room, 1.4 m in front of the robot
      - {t: 9.0, at: [3.0, 3.6]}
      - {t: 10.5, at: [4.0, 3.0]}
      - {t: 13.0, at: [5.8, 3.0]}                 # through D1, ahead of the robot
      - {t: 15.5, at: [5.8, 4.5]}
      - {t: 17.5, at: [7.2, 4.5]}                 # through D3
      - {t: 20.5, at: [9.3, 4.7], yaw_deg: 180}   # kitchen: 1.1 m in front of the robot at 30 s
      - {t: 66.0, at: [9.3, 4.7], yaw_deg: 180}   # leaves after the robot
      - {t: 69.0, at: [7.2, 4.5]}
      - {t: 71.5, at: [5.8, 4.5]}
      - {t: 74.0, at: [5.8, 3.0]}
      - {t: 76.5, at: [4.4, 3.0], yaw_deg: 180}   # living room: 1.4 m in front of the robot at 110 s
    head:
      - {t: 0, look_at: robot}
      - {t: 9.0, yaw_deg: 0}
      - {t: 21.0, yaw_deg: 0}
      - {t: 23.0, look_at: robot}
      - {t: 65.0, look_at: robot}
      - {t: 66.0, yaw_deg: 0}
      - {t: 100.0, yaw_deg: 0}
      - {t: 104.0, look_at: robot}
    voice: {espeak: en+f4, pitch: 55, speed: 150}
    speech:
      - {start: 31.0, end: 33.5, text: "This is the kitchen."}
      - {start: 111.0, end: 113.5, text: "And this is the living room."}
