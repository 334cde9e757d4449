# A small balanced dataset of the paper's conditions with the reference gearbox:
# healthy, outer, inner, spall, outer+spall, inner+spall (defect x spall), each at two defect
# widths, two loads and two speeds: 6 x 2 x 2 x 2 = 48 cases, 8 per condition.
#
#   hertz sweep models/sweeps/paper_faults.yaml --out data/paper_faults
model: ../gearbox_24dof.lua
set: {defect_bearing: 1, defect_depth_mm: 1.0}
sim: {settle: 0.1, duration: 0.5, fs: 20000, channels: [sensor, h1_acc_x, mesh_force, pinion_speed]}
axes:
  defect: [none, outer, inner]
  spall: [false, true]
  defect_width_mm: [0.2, 0.6]
  load_Nm: [20, 50]
  speed_rpm: {uniform: [1200, 1800], count: 2}
labels: [defect, spall, defect_width_mm, spall_width_mm]
seed: 2025
noise: {snr_db: 25}
