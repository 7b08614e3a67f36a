# The training tour of system 4 (gist place recognition, §5 of the paper: "images captured from
# the robot viewpoint at those locations by panning the camera about 90-120 degrees"): the
# apartment of apartment.yaml (`base:`: same rooms, furniture, textures and mounts) seen from 40
# viewpoints, ten per room, none of them a stop of apartment.yaml's home tour (the test tour):
# each at least 0.6 m from those stops and 0.35 m from the furniture, spread over the room's
# free floor (farthest-point sampling), at least 0.6 m from the walls. At each viewpoint the
# robot turns 120 degrees on the spot in 6 s (20 deg/s; the camera stays straight ahead, so the
# turn is the pan), facing the room's middle (or 50 degrees either side of it; in the narrow
# hallway north, south, east or west in turn), then jumps to the next viewpoint in 0.2 s: the
# frames of the jumps belong to no viewpoint and tests/systems/biron_places_dataset.py drops
# them (it keeps the frames between two keys of one position). Viewpoints 0-31 (eight per room)
# train the place classifier; 32-39 (two per room) are held out for the rejection perceptron.
# Schema: docs/scenes.md.
base: apartment.yaml
name: apartment_train
seed: 8
duration: 248

robot:
  path:
    - {t: 0, at: [1.5, 2.4], yaw_deg: -69}            #  0 train: living room, facing E
    - {t: 6, at: [1.5, 2.4], yaw_deg: 51}
    - {t: 6.2, at: [4.1, 0.6], yaw_deg: -236}         #  1 train: living room, facing W
    - {t: 12.2, at: [4.1, 0.6], yaw_deg: -116}
    - {t: 12.4, at: [3.7, 2.8], yaw_deg: 95}          #  2 train: living room, facing NW
    - {t: 18.4, at: [3.7, 2.8], yaw_deg: 215}
    - {t: 18.6, at: [0.6, 0.6], yaw_deg: -19}         #  3 train: living room, facing NE
    - {t: 24.6, at: [0.6, 0.6], yaw_deg: 101}
    - {t: 24.8, at: [2.3, 0.8], yaw_deg: 72}          #  4 train: living room, facing NW
    - {t: 30.8, at: [2.3, 0.8], yaw_deg: 192}
    - {t: 31, at: [2.3, 3.9], yaw_deg: -193}          #  5 train: living room, facing SW
    - {t: 37, at: [2.3, 3.9], yaw_deg: -73}
    - {t: 37.2, at: [0.7, 3.8], yaw_deg: -101}        #  6 train: living room, facing SE
    - {t: 43.2, at: [0.7, 3.8], yaw_deg: 19}
    - {t: 43.4, at: [3.3, 1.6], yaw_deg: -229}        #  7 train: living room, facing W
    - {t: 49.4, at: [3.3, 1.6], yaw_deg: -109}
    - {t: 49.6, at: [5.8, 6.9], yaw_deg: 30}          #  8 train: hallway, facing N
    - {t: 55.6, at: [5.8, 6.9], yaw_deg: 150}
    - {t: 55.8, at: [5.8, 1.7], yaw_deg: -150}        #  9 train: hallway, facing S
    - {t: 61.8, at: [5.8, 1.7], yaw_deg: -30}
    - {t: 62, at: [5.8, 3.9], yaw_deg: -60}           # 10 train: hallway, facing E
    - {t: 68, at: [5.8, 3.9], yaw_deg: 60}
    - {t: 68.2, at: [5.8, 5.4], yaw_deg: -240}        # 11 train: hallway, facing W
    - {t: 74.2, at: [5.8, 5.4], yaw_deg: -120}
    - {t: 74.4, at: [5.8, 2.4], yaw_deg: 30}          # 12 train: hallway, facing N
    - {t: 80.4, at: [5.8, 2.4], yaw_deg: 150}
    - {t: 80.6, at: [5.8, 2.0], yaw_deg: -150}        # 13 train: hallway, facing S
    - {t: 86.6, at: [5.8, 2.0], yaw_deg: -30}
    - {t: 86.8, at: [5.8, 7.2], yaw_deg: -60}         # 14 train: hallway, facing E
    - {t: 92.8, at: [5.8, 7.2], yaw_deg: 60}
    - {t: 93, at: [5.8, 3.6], yaw_deg: -240}          # 15 train: hallway, facing W
    - {t: 99, at: [5.8, 3.6], yaw_deg: -120}
    - {t: 99.2, at: [8.5, 5.2], yaw_deg: -35}         # 16 train: kitchen, facing NE
    - {t: 105.2, at: [8.5, 5.2], yaw_deg: 85}
    - {t: 105.4, at: [7.2, 7.1], yaw_deg: -62}        # 17 train: kitchen, facing E
    - {t: 111.4, at: [7.2, 7.1], yaw_deg: 58}
    - {t: 111.6, at: [9.6, 7.1], yaw_deg: -238}       # 18 train: kitchen, facing W
    - {t: 117.6, at: [9.6, 7.1], yaw_deg: -118}
    - {t: 117.8, at: [7.2, 3.8], yaw_deg: -4}         # 19 train: kitchen, facing NE
    - {t: 123.8, at: [7.2, 3.8], yaw_deg: 116}
    - {t: 124, at: [9.1, 3.6], yaw_deg: 100}          # 20 train: kitchen, facing W
    - {t: 130, at: [9.1, 3.6], yaw_deg: 220}
    - {t: 130.2, at: [7.2, 5.6], yaw_deg: -112}       # 21 train: kitchen, facing SE
    - {t: 136.2, at: [7.2, 5.6], yaw_deg: 8}
    - {t: 136.4, at: [8.6, 6.4], yaw_deg: -163}       # 22 train: kitchen, facing S
    - {t: 142.4, at: [8.6, 6.4], yaw_deg: -43}
    - {t: 142.6, at: [7.6, 4.7], yaw_deg: 37}         # 23 train: kitchen, facing N
    - {t: 148.6, at: [7.6, 4.7], yaw_deg: 157}
    - {t: 148.8, at: [1.1, 6.0], yaw_deg: -46}        # 24 train: dining room, facing E
    - {t: 154.8, at: [1.1, 6.0], yaw_deg: 74}
    - {t: 155, at: [4.4, 7.1], yaw_deg: -168}         # 25 train: dining room, facing S
    - {t: 161, at: [4.4, 7.1], yaw_deg: -48}
    - {t: 161.2, at: [3.6, 5.2], yaw_deg: 24}         # 26 train: dining room, facing N
    - {t: 167.2, at: [3.6, 5.2], yaw_deg: 144}
    - {t: 167.4, at: [2.5, 7.5], yaw_deg: -150}       # 27 train: dining room, facing S
    - {t: 173.4, at: [2.5, 7.5], yaw_deg: -30}
    - {t: 173.6, at: [0.7, 7.5], yaw_deg: -43}        # 28 train: dining room, facing E
    - {t: 179.6, at: [0.7, 7.5], yaw_deg: 77}
    - {t: 179.8, at: [2.4, 5.2], yaw_deg: -25}        # 29 train: dining room, facing NE
    - {t: 185.8, at: [2.4, 5.2], yaw_deg: 95}
    - {t: 186, at: [0.7, 5.2], yaw_deg: -27}          # 30 train: dining room, facing NE
    - {t: 192, at: [0.7, 5.2], yaw_deg: 93}
    - {t: 192.2, at: [3.7, 7.5], yaw_deg: -146}       # 31 train: dining room, facing S
    - {t: 198.2, at: [3.7, 7.5], yaw_deg: -26}
    - {t: 198.4, at: [1.3, 1.4], yaw_deg: -75}        # 32 held-out: living room, facing E
    - {t: 204.4, at: [1.3, 1.4], yaw_deg: 45}
    - {t: 204.6, at: [2.5, 2.6], yaw_deg: 82}         # 33 held-out: living room, facing NW
    - {t: 210.6, at: [2.5, 2.6], yaw_deg: 202}
    - {t: 210.8, at: [5.8, 5.2], yaw_deg: 30}         # 34 held-out: hallway, facing N
    - {t: 216.8, at: [5.8, 5.2], yaw_deg: 150}
    - {t: 217, at: [5.8, 6.7], yaw_deg: -150}         # 35 held-out: hallway, facing S
    - {t: 223, at: [5.8, 6.7], yaw_deg: -30}
    - {t: 223.2, at: [8.2, 3.9], yaw_deg: -27}        # 36 held-out: kitchen, facing NE
    - {t: 229.2, at: [8.2, 3.9], yaw_deg: 93}
    - {t: 229.4, at: [9.2, 4.6], yaw_deg: 70}         # 37 held-out: kitchen, facing NW
    - {t: 235.4, at: [9.2, 4.6], yaw_deg: 190}
    - {t: 235.6, at: [1.2, 6.8], yaw_deg: -129}       # 38 held-out: dining room, facing S
    - {t: 241.6, at: [1.2, 6.8], yaw_deg: -9}
    - {t: 241.8, at: [3.8, 6.6], yaw_deg: -229}       # 39 held-out: dining room, facing W
    - {t: 247.8, at: [3.8, 6.6], yaw_deg: -109}
