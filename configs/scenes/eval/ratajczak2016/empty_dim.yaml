# Table II evaluation, room A: nobody is present. Only the furniture, and the light dims to
# 40 % and comes back: every detection here is a false alarm (the paper's hypothesis 1, "the
# robot will sometimes not be in presence of a human being").
name: empty_dim
base: room_a.yaml
seed: 105
duration: 10

lighting:
  gain: [[0, 1.0], [2.0, 1.0], [3.5, 0.4], [6.0, 0.4], [7.5, 1.0]]
