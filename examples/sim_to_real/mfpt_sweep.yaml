# Sim-to-real on the MFPT rig (models/bearing_rig.lua, preset mfpt): a labelled training set of
# inner- and outer-race faults with what is not known of the measured rig drawn at random from
# documented ranges (docs/realism.md): the load 0-300 lbf, the pit's width 0.3-0.8 mm, the slip
# 0.5-2 %, the inner raceway's eccentricity 0-8 um, the races' waviness 0.1-0.5 um, the
# unbalance 20-200 g mm, and the rig's broadband background (0.3 g).
# 2 faults x 4 loads x 2 widths x 2 slips x 2 = 64 cases of 1 s at 48,828 Hz.
#
#   examples/sim_to_real/loop.sh     # this sweep, the 14 twins, the table, the classifier
model: ../../models/bearing_rig.lua
set: {preset: mfpt}
sim: {settle: 0.1, duration: 1.0, fs: 48828, channels: [sensor, shaft_speed]}
axes:
  defect: [outer, inner]
  radial_load_lbf: {uniform: [0, 300], count: 4}
  defect_width_mm: {uniform: [0.3, 0.8], count: 2}
  slip: {uniform: [0.005, 0.02], count: 2}
  eccentricity_um: {uniform: [0, 8], count: 2}
  waviness_um: {uniform: [0.1, 0.5], count: 1}
  unbalance_g_mm: {uniform: [20, 200], count: 1}
  defect_angle_deg: {uniform: [-105, -75], count: 1}
labels: [defect, radial_load_lbf, defect_width_mm]
seed: 1995
noise: {rms: 3.0}
adc: {bits: 16, range: 400}
