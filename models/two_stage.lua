-- A two-stage parallel spur gearbox on six ball bearings, wired from elements only
-- (docs/models.md has its diagram; physics.md 2.6 for the mesh conventions).
--
--   motor ~Kf1~ shaft 1 (pinion 1, z1) ==mesh1== shaft 2 (gear 2, z2 | pinion 3, z3)
--                                                  ==mesh2== shaft 3 (gear 4, z4) ~Kf2~ load (brake)
--   each shaft on two ball bearings: journal (inner race) --Ks-- shaft centre,
--   housing (outer race) --Kh-- ground.  Shaft 2 turns against shaft 1, shaft 3 with shaft 1.
--
-- The centre lines come from the bodies' positions, so the stage-2 pinion (on shaft 2) turns
-- clockwise when the input turns counter-clockwise; both meshes have backlash, so the loaded
-- flank follows from the transmitted torque whichever way the input turns (speed_rpm < 0 runs it
-- backwards, the brake still opposing the output).
--
--   hertz run models/two_stage.lua --out two.csv
--   hertz run models/two_stage.lua --set speed_rpm=-1500 --set defect=outer --set defect_bearing=3
model "two_stage"
local bearings = require "bearings"
local machine = require "machine"

local speed    = param{name = "speed_rpm", default = 1500, unit = "rpm", doc = "input speed (negative: clockwise)"}
local load     = param{name = "load_Nm", default = 40, unit = "N*m", min = 0, doc = "brake torque on the output shaft"}
local defect   = param{name = "defect", default = "none", choices = {"none", "outer", "inner", "ball"},
                       doc = "localized bearing defect"}
local dbearing = param{name = "defect_bearing", default = 1, min = 1, max = 6, integer = true,
                       doc = "which bearing: 1-2 input shaft, 3-4 intermediate, 5-6 output"}
local dwidth   = param{name = "defect_width_mm", default = 0.5, unit = "mm", min = 0, doc = "defect width"}
local ddepth   = param{name = "defect_depth_mm", default = 1.0, unit = "mm", min = 0, doc = "defect depth"}
local spall    = param{name = "spall", default = false, doc = "tooth spall on tooth 1 of gear `spall_gear`, on its loaded face"}
local sgear    = param{name = "spall_gear", default = 1, min = 1, max = 4, integer = true,
                       doc = "1 pinion 1, 2 gear 2, 3 pinion 3, 4 gear 4"}
local swidth   = param{name = "spall_width_mm", default = 10, unit = "mm", min = 0, doc = "spall width across the face"}
local sensor   = param{name = "sensor", default = "1y",
                       choices = {"1x", "1y", "2x", "2y", "3x", "3y", "4x", "4y", "5x", "5y", "6x", "6y"},
                       doc = "the `sensor` channel: housing number and direction (acceleration)"}
local layout   = param{name = "layout_deg", default = 0, unit = "deg",
                       doc = "turns the whole layout (and the bearings' ball sets) by this angle"}
local stage2   = param{name = "stage2_angle_deg", default = 60, unit = "deg",
                       doc = "direction of shaft 3 from shaft 2, relative to the stage-1 centre line"}
local backlash = param{name = "backlash_um", default = 60, unit = "um", min = 0, doc = "backlash of both meshes"}
local btname   = param{name = "bearing_type", default = "ball", choices = {"ball", "roller"},
                       doc = "ball, or roller: the cylindrical roller presets of the same envelopes (6304 -> NU304, 6207 -> NU207)"}
-- signals that look measured (physics.md 12), off by default
local sr       = machine.shaft_rate_params()   -- unbalance_g_mm, misalignment_um
local slip     = param{name = "slip", default = 0, min = 0, max = 0.2, doc = "RMS random cage-speed fluctuation of every bearing"}
local seed     = param{name = "seed", default = 1, min = 0, doc = "seed of the random slip"}

-- gears: stage 1 m = 1.5 mm 25/84, stage 2 m = 2 mm 27/71, 20 deg, 25 mm faces
local a0 = deg(20)
local m1, z1, z2 = mm(1.5), 25, 84
local m2, z3, z4 = mm(2.0), 27, 71
local rb = function(m, z) return 0.5 * m * z * math.cos(a0) end
local rb1, rb2, rb3, rb4 = rb(m1, z1), rb(m1, z2), rb(m2, z3), rb(m2, z4)
local a1, a2 = 0.5 * m1 * (z1 + z2), 0.5 * m2 * (z3 + z4)
local g1, g2 = deg(layout), deg(layout + stage2)
local p1 = {0, 0}
local p2 = {a1 * math.cos(g1), a1 * math.sin(g1)}
local p3 = {p2[1] + a2 * math.cos(g2), p2[2] + a2 * math.sin(g2)}

local d = speed >= 0 and 1 or -1          -- sense of the input
local T_out = load
local T_mid = T_out * z3 / z4             -- ideal torques through the train
local T_in = T_mid * z1 / z2
local F1, F2 = T_in / rb1, T_mid / rb3    -- mesh forces T/Rb

local s1 = body{name = "shaft1", dofs = {"x", "y", "theta"}, mass = 0.6, inertia = 2e-4, position = p1}
local s2 = body{name = "shaft2", dofs = {"x", "y", "theta"}, mass = 2.8, inertia = 5.5e-3, position = p2}
local s3 = body{name = "shaft3", dofs = {"x", "y", "theta"}, mass = 4.0, inertia = 1.6e-2, position = p3}
local motor_rotor = body{name = "motor", dofs = {"theta"}, inertia = 2e-3}
local load_rotor = body{name = "load", dofs = {"theta"}, inertia = 5e-2}
local Kf1, Kf2 = 1e4, 1e5
shaft{name = "input_shaft", a = motor_rotor.theta, b = s1.theta, k = Kf1, c = 0.06}
shaft{name = "output_shaft", a = s3.theta, b = load_rotor.theta, k = Kf2, c = 3}
motor{name = "drive", dof = motor_rotor.theta, torque = d * T_in, slope = 2.0, speed = rpm(speed)}
force{name = "brake", dof = load_rotor.theta, value = -d * T_out}   -- opposes the output's rotation
-- unbalance on every shaft, the input coupling's misalignment on shaft 1
machine.shaft_rate{name = "shaft1", body = s1, shaft = s1.theta, unbalance_g_mm = sr.unbalance_g_mm,
                   misalignment_um = sr.misalignment_um}
machine.shaft_rate{name = "shaft2", body = s2, shaft = s2.theta, unbalance_g_mm = sr.unbalance_g_mm, phase = 1.0}
machine.shaft_rate{name = "shaft3", body = s3, shaft = s3.theta, unbalance_g_mm = sr.unbalance_g_mm, phase = 2.0}

-- spall on tooth 1 of the chosen gear, on the face that carries the load: mesh 1's ccw faces
-- when the input turns counter-clockwise, mesh 2's cw faces (its pinion turns clockwise)
local spalls = {{}, {}}
if spall then
  local mesh = sgear <= 2 and 1 or 2
  local face = ((mesh == 1) == (d > 0)) and "ccw" or "cw"
  spalls[mesh] = {{member = (sgear % 2 == 1) and "pinion" or "gear", tooth = 1, width = mm(swidth),
                   depth = mm(0.5), length = mm(1.5), flank = face}}
end
gear_mesh{name = "mesh1", pinion = s1, gear = s2, module = m1, z_pinion = z1, z_gear = z2,
          pressure_angle = a0, width = mm(25), bore_pinion = mm(10), bore_gear = mm(20),
          backlash = um(backlash), spalls = spalls[1]}
gear_mesh{name = "mesh2", pinion = s2, gear = s3, module = m2, z_pinion = z3, z_gear = z4,
          pressure_angle = a0, width = mm(25), bore_pinion = mm(17.5), bore_gear = mm(20),
          backlash = um(backlash), spalls = spalls[2]}

-- six bearings: 6304 on the input shaft, 6207 on the others
local btype = {"6304", "6304", "6207", "6207", "6207", "6207"}
local shafts = {s1, s1, s2, s2, s3, s3}
local housings = {}
for j = 1, 6 do
  local sh = shafts[j]
  local inner = body{name = "inner" .. j, dofs = {"x", "y"}, mass = 0.08}
  local outer = body{name = "outer" .. j, dofs = {"x", "y"}, mass = 0.6}
  spring{name = "support" .. j .. "_x", a = sh.x, b = inner.x, k = 8e7, c = 500}
  spring{name = "support" .. j .. "_y", a = sh.y, b = inner.y, k = 8e7, c = 500}
  spring{name = "mount" .. j .. "_x", a = outer.x, k = 5e7, c = 800}
  spring{name = "mount" .. j .. "_y", a = outer.y, k = 5e7, c = 800}
  local defects = {}
  if defect ~= "none" and j == dbearing then
    defects = {{race = defect, width = mm(dwidth), depth = mm(ddepth), angle = deg(layout - 90), profile = "halfsine"}}
  end
  local construct = btname == "roller" and roller_bearing or ball_bearing
  construct(bearings.with(bearings.as(btype[j], btname), {name = "bearing" .. j, inner = inner, outer = outer,
    shaft = sh.theta, clearance = um(5), zeta = 0.05, cage_phase = deg(layout), defects = defects,
    slip = slip, seed = seed}))
  housings[j] = outer
end

-- start at speed on the loaded flanks, with the static twists (mean mesh stiffness ~5e8 N/m)
local w1 = rpm(speed)
local w2 = -w1 * z1 / z2
local w3 = -w2 * z3 / z4
local Km = 5e8
local b = um(backlash)
-- windup rbp th_p + rbg th_g: +F/Km on ccw faces, -(F/Km + b) on cw faces (physics.md 2.6)
local wind1 = d > 0 and F1 / Km or -(F1 / Km + b)
local wind2 = d > 0 and -(F2 / Km + b) or F2 / Km
local th1 = wind1 / rb1
local th3 = wind2 / rb4
initial{dof = motor_rotor.theta, vel = w1, disp = th1 + d * T_in / Kf1}
initial{dof = s1.theta, vel = w1, disp = th1}
initial{dof = s2.theta, vel = w2}
initial{dof = s3.theta, vel = w3, disp = th3}
initial{dof = load_rotor.theta, vel = w3, disp = th3 - d * T_out / Kf2}
simulation{t_end = 0.5, settle = 0.1, fs = 25600}

local sj, saxis = tonumber(sensor:sub(1, 1)), sensor:sub(2, 2)
channel{name = "sensor", dof = housings[sj][saxis], quantity = "acceleration"}
channel{name = "mesh1_force", element = "mesh1", output = "load"}
channel{name = "mesh2_force", element = "mesh2", output = "load"}
channel{name = "output_speed", dof = s3.theta, quantity = "velocity"}
for j = 1, 6 do
  channel{name = "bearing" .. j .. "_fx", element = "bearing" .. j, output = "fx"}
  channel{name = "bearing" .. j .. "_fy", element = "bearing" .. j, output = "fy"}
end
