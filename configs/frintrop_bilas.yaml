# System 3: the bimodal laser-based attention system BILAS of
# S. Frintrop, E. Rome, A. Nüchter, H. Surmann, "A Bimodal Laser-Based Attention System"
# (2005; §3.1, §4 with Fig. 3 and the algorithm of Fig. 4), as a graph of generic nodes.
# Every value the paper gives is used as given; every value it leaves open is marked "open:"
# with the reason for the choice.
#
#   §3.1   one scan gives range and reflectance in one pass; reflectance -> gray directly,
#          range -> gray with the square-root proximity bias p = I - sqrt(d / max) I, max 10 m
#   Fig. 4 per mode, in parallel: 5 pyramid scales; intensity: on-off and off-on
#          center-surround differences apart (centers 2-4, surround radii 3 and 7), summed at
#          scale 2, /6; orientation: Gabor 0/45/90/135 deg on scales 2-4, summed at scale 2, /3
#          I = n(0,m)(w(I_on-off) + w(I_off-on)),  O = n(0,m)(sum w(O_theta)),
#          S_mode = n(0,m)(w(I) + w(O)),  S = n(0,m)(w(S_depth) + w(S_reflectance)),
#          w(map) = map / sqrt(#local maxima near the global maximum)
#   §4.3   global maximum -> region growing -> elliptic focus -> inhibition of return, N foci
#
#   §6     the focus regions only are classified: Haar-like features of each region of the
#          reflectance image (integral images) -> boosted stumps (AdaBoost), one-vs-all over
#          chair / person / other object / background; the model configs/models/bilas_objects.txt
#          is trained by `saccade train` on patches of simulated scans with truth
#          (tests/systems/frintrop_bilas_dataset.py; docs/systems.md, "Classification of the
#          focus regions", gives the commands and the held-out figures)
#
# Outputs (relative paths: `--out DIR` puts them in DIR), one file per scan k:
#   frintrop_bilas/depth_k.png        the depth image (Eq. 1) with the foci, numbered #0 (first)
#                                     to #4, as ellipses over their regions
#   frintrop_bilas/reflectance_k.png  the reflectance image with the same foci
#   frintrop_bilas/saliency_k.png     the global saliency map S (heat map) with the foci
#   frintrop_bilas/recognized_k.png   the reflectance image with each focus region labelled by
#                                     its class ("background": nothing recognized)
#   frintrop_bilas.jsonl              per scan one "objects" record: the foci in the order
#                                     attended (box and semi-axes in scan pixels, peak and mean
#                                     saliency, region area in map pixels)
#   frintrop_bilas_objects.jsonl      per scan one "objects" record: the recognized objects,
#                                     the foci in the same order with label = class and score =
#                                     the class's AdaBoost margin in [-1, 1]
#
# Run on the simulated office and corridor (configs/scenes/office_corridor.yaml, 30 s, one scan
# every 2 s):
#   saccade run configs/frintrop_bilas.yaml --out out/bilas
#   saccade run configs/frintrop_bilas.yaml --out out/bilas --set scanner.end=2   (one scan)
# Run on recordings: organized PCD scans with fields x y z intensity (what
# configs/examples/sim_record_sick3d.yaml writes; a file, a folder or a glob):
#   saccade run configs/frintrop_bilas.yaml --out out/bilas-rec \
#     --set scanner.backend=file --set scanner.pcd=rec/recording/sick3d/scan_000000.pcd
# (paths given with --set are relative to the current directory). A recording whose intensity
# is in device units rather than [0, 1] wants --set reflectance_image.normalize=percentile.
saccade: 1
name: frintrop_bilas
mode: replay
threads: 1
nodes:
  # The scanner: range and reflectance of one scan in one pass (§3.1).
  scanner:
    plugin: saccade.drivers.sick3d
    # 361 x 210 is the simulated SICK's nearest to the paper's 360 x 211 scans (§5).
    # open: the scan time; the paper's device takes 1.2-15 s a scan, 2 s here.
    params: { backend: sim, scene: scenes/office_corridor.yaml, points: "361", slices: "210",
              scan_time: 2.0 }

  # §3.1: rendering. GRAY8, as the paper's images (I = 255, the maximal intensity value).
  depth_image:
    plugin: saccade.laser.range_image
    inputs: { range: scanner.range }
    params: { max_range: 10.0, format: gray8 }          # Eq. 1, max = 1000 cm
  reflectance_image:
    plugin: saccade.laser.reflectance_image
    inputs: { reflectance: { from: scanner.reflectance, sync: exact } }
    # open: the paper converts the reflectance "directly" to gray without a scale; the SICK's
    # (and the simulator's) [0, 1] is used as it is.
    params: { normalize: fixed, format: gray8 }

  # Fig. 4, depth mode: feature maps (5 scales, centers 2-4, radii 3 and 7; Gabor on 2-4).
  depth_intensity:
    plugin: saccade.saliency.center_surround
    inputs: { image: depth_image.image }
    params: { centers: [2, 3, 4], radii: [3, 7], mode: on_off }
  depth_orientation:
    plugin: saccade.saliency.gabor_orientation
    inputs: { image: depth_image.image }
    # open: the paper gives no Gabor parameters; the node's defaults (wavelength 6 px, sigma
    # 2.5 px, 11 x 11 on each scale) answer bars 12-48 px wide in the scan, the size of doors,
    # chairs and table legs at 2-5 m.
    params: { scales: [2, 3, 4], wavelength: 6, sigma: 2.5, kernel_size: 11, response: even }
  # Conspicuity maps and the mode map, each n(0, m)(sum of w(map)).
  # open: the "pre-specified range from the global maximum" in which w() counts local maxima;
  # peak_fraction 0.5 (maxima of at least half the global maximum) in every fusion.
  depth_intensity_map:
    plugin: saccade.fusion.uniqueness
    inputs:
      in0: depth_intensity.on_off
      in1: { from: depth_intensity.off_on, sync: exact }
    params: { peak_fraction: 0.5, scale: inputs_max }
  depth_orientation_map:
    plugin: saccade.fusion.uniqueness
    inputs:
      in0: depth_orientation.o0
      in1: { from: depth_orientation.o45, sync: exact }
      in2: { from: depth_orientation.o90, sync: exact }
      in3: { from: depth_orientation.o135, sync: exact }
    params: { peak_fraction: 0.5, scale: inputs_max }
  depth_saliency:
    plugin: saccade.fusion.uniqueness
    inputs:
      in0: depth_intensity_map.fused
      in1: { from: depth_orientation_map.fused, sync: exact }
    params: { peak_fraction: 0.5, scale: inputs_max }

  # Fig. 4, reflectance mode: the same.
  reflectance_intensity:
    plugin: saccade.saliency.center_surround
    inputs: { image: reflectance_image.image }
    params: { centers: [2, 3, 4], radii: [3, 7], mode: on_off }
  reflectance_orientation:
    plugin: saccade.saliency.gabor_orientation
    inputs: { image: reflectance_image.image }
    params: { scales: [2, 3, 4], wavelength: 6, sigma: 2.5, kernel_size: 11, response: even }
  reflectance_intensity_map:
    plugin: saccade.fusion.uniqueness
    inputs:
      in0: reflectance_intensity.on_off
      in1: { from: reflectance_intensity.off_on, sync: exact }
    params: { peak_fraction: 0.5, scale: inputs_max }
  reflectance_orientation_map:
    plugin: saccade.fusion.uniqueness
    inputs:
      in0: reflectance_orientation.o0
      in1: { from: reflectance_orientation.o45, sync: exact }
      in2: { from: reflectance_orientation.o90, sync: exact }
      in3: { from: reflectance_orientation.o135, sync: exact }
    params: { peak_fraction: 0.5, scale: inputs_max }
  reflectance_saliency:
    plugin: saccade.fusion.uniqueness
    inputs:
      in0: reflectance_intensity_map.fused
      in1: { from: reflectance_orientation_map.fused, sync: exact }
    params: { peak_fraction: 0.5, scale: inputs_max }

  # Fig. 4: the global saliency map S = n(0, m)(w(S_depth) + w(S_reflectance)).
  global_saliency:
    plugin: saccade.fusion.uniqueness
    inputs:
      in0: depth_saliency.fused
      in1: { from: reflectance_saliency.fused, sync: exact }
    params: { peak_fraction: 0.5, scale: inputs_max }

  # §4.3: foci of attention with inhibition of return, in scan pixels (the depth image's size).
  foci:
    plugin: saccade.attention.foa
    inputs:
      map: global_saliency.fused
      image: { from: depth_image.image, sync: exact }
    # open: the number of foci (the paper's figures show up to 5; "N" in Fig. 4), the
    # similarity range of the region growing ("similar values within a certain range") and
    # the end of the search: the node's defaults (values within 25 % of the peak; IOR clears
    # the hill down to half the peak so that the next focus goes to the next hill; no focus
    # below a tenth of the first).
    params: { max_foci: 5, similarity: 0.25, inhibition: 0.5, stop_fraction: 0.1,
              connectivity: 8, label: "" }

  # §6: classification of the focus regions only. Haar-like features of each focus box (the
  # 24 px window's 10,344 features; only the ~200 the model reads are computed) -> AdaBoost.
  # open: the paper's classifier (Viola-Jones, trained on office chairs and the robot) runs on
  # the laser images without saying which; one mode is used here, the reflectance image (on
  # the training split both images give a held-out accuracy of 0.70, docs/systems.md), and one
  # boosted classifier rather than a cascade: only 5 regions a scan are classified.
  # open: the context around a focus region; a focus region often lies inside its object (a
  # flat patch), so each box is grown by its own size on every side (margin 1: held-out
  # accuracy on the evaluation scans 0.65, against 0.51 with margin 0.5 and 0.49 without).
  haar:
    plugin: saccade.features.haar
    inputs:
      image: reflectance_image.image
      regions: { from: foci.objects, sync: exact }
    # must equal the haar node of configs/models/bilas_objects_train.yaml (the model's feature
    # numbers refer to this feature set)
    params: { window: 24, position_step: 2, size_step: 2, margin: 1.0,
              model: models/bilas_objects.txt }
  classifier:
    plugin: saccade.classify.adaboost
    inputs:
      features: haar.features
      objects: { from: foci.objects, sync: exact }
    params: { model: models/bilas_objects.txt }

  # Outputs: the paper's figures (the foci on the laser images), and the foci as JSON lines.
  depth_view:
    plugin: saccade.io.overlay
    inputs:
      image: depth_image.image
      objects: { from: foci.objects, sync: exact }
    params: { shape: ellipse, thickness: 1, scores: false, font_scale: 0.4 }
  reflectance_view:
    plugin: saccade.io.overlay
    inputs:
      image: reflectance_image.image
      objects: { from: foci.objects, sync: exact }
    params: { shape: ellipse, thickness: 1, scores: false, font_scale: 0.4 }
  saliency_view:
    plugin: saccade.io.overlay
    inputs:
      image: depth_image.image
      map: { from: global_saliency.fused, sync: exact }
      objects: { from: foci.objects, sync: exact }
    params: { alpha: 1.0, colormap: inferno, shape: ellipse, thickness: 1, scores: false,
              font_scale: 0.4, color: [255, 255, 0] }
  recognized_view:
    plugin: saccade.io.overlay
    inputs:
      image: reflectance_image.image
      objects: { from: classifier.labeled, sync: exact }
    params: { shape: ellipse, thickness: 1, scores: false, font_scale: 0.35,
              color: [0, 200, 255] }
  depth_file:
    plugin: saccade.io.image_writer
    inputs: { image: depth_view.rendered }
    params: { path: "frintrop_bilas/depth_{index:03}.png" }
  reflectance_file:
    plugin: saccade.io.image_writer
    inputs: { image: reflectance_view.rendered }
    params: { path: "frintrop_bilas/reflectance_{index:03}.png" }
  saliency_file:
    plugin: saccade.io.image_writer
    inputs: { image: saliency_view.rendered }
    params: { path: "frintrop_bilas/saliency_{index:03}.png" }
  recognized_file:
    plugin: saccade.io.image_writer
    inputs: { image: recognized_view.rendered }
    params: { path: "frintrop_bilas/recognized_{index:03}.png" }
  foci_log:
    plugin: saccade.io.jsonl_writer
    inputs: { objects: foci.objects }
    params: { path: frintrop_bilas.jsonl }
  objects_log:
    plugin: saccade.io.jsonl_writer
    inputs: { objects: classifier.labeled }
    params: { path: frintrop_bilas_objects.jsonl }
