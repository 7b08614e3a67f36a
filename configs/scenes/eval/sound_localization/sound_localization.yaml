# Sound localization accuracy of system 1 (Ratajczak et al. 2016, §III.D.5; issue deliverable 5):
# speech from 2.5 m at azimuths -60 ... +60 degrees in 15-degree steps (left positive), at five
# voice levels (68 to 48 dB SPL at 1 m: about 20 to 0 dB SNR) against the robot's own noise
# (ego noise 40 dB, room noise 30 dB). Each of the 45 sound sources (id az<azimuth>_db<level>)
# speaks alone for 1.2 s in its own 1.4 s slot, in order of level, then azimuth. The sources
# are at the microphones' height (1.1 m), so the azimuth is also the angle the interaural time
# difference measures. The microphone simulation has no reverberation.
# tests/systems/sound_localization_eval.py renders it with and without sensor noise to compute
# the SNR of each level. Schema: docs/scenes.md.
name: sound_localization
seed: 51
duration: 63.6

rooms:
  - label: hall
    min: [0, 0]
    max: [10, 10]
    height: 3.0
    floor: {color: "#8c8a84", texture: {kind: noise, color2: "#5f5d58", scale: 0.05}}
    walls: {color: "#c8c0b0", texture: {kind: noise, color2: "#8e8676", scale: 0.05}}

sounds:
  - {id: az-60_db68, kind: speech, position: [6.3000, 2.8349, 1.1], level_db: 68,
     text: "Hello, one two three four five.", active: [[0.3, 1.5]]}
  - {id: az-45_db68, kind: speech, position: [6.8178, 3.2322, 1.1], level_db: 68,
     text: "Hello, one two three four five.", active: [[1.7, 2.9]]}
  - {id: az-30_db68, kind: speech, position: [7.2151, 3.7500, 1.1], level_db: 68,
     text: "Hello, one two three four five.", active: [[3.1, 4.3]]}
  - {id: az-15_db68, kind: speech, position: [7.4648, 4.3530, 1.1], level_db: 68,
     text: "Hello, one two three four five.", active: [[4.5, 5.7]]}
  - {id: az0_db68, kind: speech, position: [7.5500, 5.0000, 1.1], level_db: 68,
     text: "Hello, one two three four five.", active: [[5.9, 7.1]]}
  - {id: az15_db68, kind: speech, position: [7.4648, 5.6470, 1.1], level_db: 68,
     text: "Hello, one two three four five.", active: [[7.3, 8.5]]}
  - {id: az30_db68, kind: speech, position: [7.2151, 6.2500, 1.1], level_db: 68,
     text: "Hello, one two three four five.", active: [[8.7, 9.9]]}
  - {id: az45_db68, kind: speech, position: [6.8178, 6.7678, 1.1], level_db: 68,
     text: "Hello, one two three four five.", active: [[10.1, 11.3]]}
  - {id: az60_db68, kind: speech, position: [6.3000, 7.1651, 1.1], level_db: 68,
     text: "Hello, one two three four five.", active: [[11.5, 12.7]]}
  - {id: az-60_db63, kind: speech, position: [6.3000, 2.8349, 1.1], level_db: 63,
     text: "Hello, one two three four five.", active: [[12.9, 14.1]]}
  - {id: az-45_db63, kind: speech, position: [6.8178, 3.2322, 1.1], level_db: 63,
     text: "Hello, one two three four five.", active: [[14.3, 15.5]]}
  - {id: az-30_db63, kind: speech, position: [7.2151, 3.7500, 1.1], level_db: 63,
     text: "Hello, one two three four five.", active: [[15.7, 16.9]]}
  - {id: az-15_db63, kind: speech, position: [7.4648, 4.3530, 1.1], level_db: 63,
     text: "Hello, one two three four five.", active: [[17.1, 18.3]]}
  - {id: az0_db63, kind: speech, position: [7.5500, 5.0000, 1.1], level_db: 63,
     text: "Hello, one two three four five.", active: [[18.5, 19.7]]}
  - {id: az15_db63, kind: speech, position: [7.4648, 5.6470, 1.1], level_db: 63,
     text: "Hello, one two three four five.", active: [[19.9, 21.1]]}
  - {id: az30_db63, kind: speech, position: [7.2151, 6.2500, 1.1], level_db: 63,
     text: "Hello, one two three four five.", active: [[21.3, 22.5]]}
  - {id: az45_db63, kind: speech, position: [6.8178, 6.7678, 1.1], level_db: 63,
     text: "Hello, one two three four five.", active: [[22.7, 23.9]]}
  - {id: az60_db63, kind: speech, position: [6.3000, 7.1651, 1.1], level_db: 63,
     text: "Hello, one two three four five.", active: [[24.1, 25.3]]}
  - {id: az-60_db58, kind: speech, position: [6.3000, 2.8349, 1.1], level_db: 58,
     text: "Hello, one two three four five.", active: [[25.5, 26.7]]}
  - {id: az-45_db58, kind: speech, position: [6.8178, 3.2322, 1.1], level_db: 58,
     text: "Hello, one two three four five.", active: [[26.9, 28.1]]}
  - {id: az-30_db58, kind: speech, position: [7.2151, 3.7500, 1.1], level_db: 58,
     text: "Hello, one two three four five.", active: [[28.3, 29.5]]}
  - {id: az-15_db58, kind: speech, position: [7.4648, 4.3530, 1.1], level_db: 58,
     text: "Hello, one two three four five.", active: [[29.7, 30.9]]}
  - {id: az0_db58, kind: speech, position: [7.5500, 5.0000, 1.1], level_db: 58,
     text: "Hello, one two three four five.", active: [[31.1, 32.3]]}
  - {id: az15_db58, kind: speech, position: [7.4648, 5.6470, 1.1], level_db: 58,
     text: "Hello, one two three four five.", active: [[32.5, 33.7]]}
  - {id: az30_db58, kind: speech, position: [7.2151, 6.2500, 1.1], level_db: 58,
     text: "Hello, one two three four five.", active: [[33.9, 35.1]]}
  - {id: az45_db58, kind: speech, position: [6.8178, 6.7678, 1.1], level_db: 58,
     text: "Hello, one two three four five.", active: [[35.3, 36.5]]}
  - {id: az60_db58, kind: speech, position: [6.3000, 7.1651, 1.1], level_db: 58,
     text: "Hello, one two three four five.", active: [[36.7, 37.9]]}
  - {id: az-60_db53, kind: speech, position: [6.3000, 2.8349, 1.1], level_db: 53,
     text: "Hello, one two three four five.", active: [[38.1, 39.3]]}
  - {id: az-45_db53, kind: speech, position: [6.8178, 3.2322, 1.1], level_db: 53,
     text: "Hello, one two three four five.", active: [[39.5, 40.7]]}
  - {id: az-30_db53, kind: speech, position: [7.2151, 3.7500, 1.1], level_db: 53,
     text: "Hello, one two three four five.", active: [[40.9, 42.1]]}
  - {id: az-15_db53, kind: speech, position: [7.4648, 4.3530, 1.1], level_db: 53,
     text: "Hello, one two three four five.", active: [[42.3, 43.5]]}
  - {id: az0_db53, kind: speech, position: [7.5500, 5.0000, 1.1], level_db: 53,
     text: "Hello, one two three four five.", active: [[43.7, 44.9]]}
  - {id: az15_db53, kind: speech, position: [7.4648, 5.6470, 1.1], level_db: 53,
     text: "Hello, one two three four five.", active: [[45.1, 46.3]]}
  - {id: az30_db53, kind: speech, position: [7.2151, 6.2500, 1.1], level_db: 53,
     text: "Hello, one two three four five.", active: [[46.5, 47.7]]}
  - {id: az45_db53, kind: speech, position: [6.8178, 6.7678, 1.1], level_db: 53,
     text: "Hello, one two three four five.", active: [[47.9, 49.1]]}
  - {id: az60_db53, kind: speech, position: [6.3000, 7.1651, 1.1], level_db: 53,
     text: "Hello, one two three four five.", active: [[49.3, 50.5]]}
  - {id: az-60_db48, kind: speech, position: [6.3000, 2.8349, 1.1], level_db: 48,
     text: "Hello, one two three four five.", active: [[50.7, 51.9]]}
  - {id: az-45_db48, kind: speech, position: [6.8178, 3.2322, 1.1], level_db: 48,
     text: "Hello, one two three four five.", active: [[52.1, 53.3]]}
  - {id: az-30_db48, kind: speech, position: [7.2151, 3.7500, 1.1], level_db: 48,
     text: "Hello, one two three four five.", active: [[53.5, 54.7]]}
  - {id: az-15_db48, kind: speech, position: [7.4648, 4.3530, 1.1], level_db: 48,
     text: "Hello, one two three four five.", active: [[54.9, 56.1]]}
  - {id: az0_db48, kind: speech, position: [7.5500, 5.0000, 1.1], level_db: 48,
     text: "Hello, one two three four five.", active: [[56.3, 57.5]]}
  - {id: az15_db48, kind: speech, position: [7.4648, 5.6470, 1.1], level_db: 48,
     text: "Hello, one two three four five.", active: [[57.7, 58.9]]}
  - {id: az30_db48, kind: speech, position: [7.2151, 6.2500, 1.1], level_db: 48,
     text: "Hello, one two three four five.", active: [[59.1, 60.3]]}
  - {id: az45_db48, kind: speech, position: [6.8178, 6.7678, 1.1], level_db: 48,
     text: "Hello, one two three four five.", active: [[60.5, 61.7]]}
  - {id: az60_db48, kind: speech, position: [6.3000, 7.1651, 1.1], level_db: 48,
     text: "Hello, one two three four five.", active: [[61.9, 63.1]]}

room_noise_db: 30

robot:
  path:
    - {t: 0, at: [5, 5], yaw_deg: 0}
  mounts:
    xtion: {position: [0.05, 0, 1.1], pitch_deg: 8}
    microphones: {position: [0.05, 0, 1.1]}
  microphone_spacing: 0.1475
  ego_noise_db: 40
