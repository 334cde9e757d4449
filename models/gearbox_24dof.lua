-- The 24-DOF gear-bearing gearbox of Zeng et al., Machines 2025, 13(4), 272 — the reference
-- model of hertz, wired entirely from elements (physics.md sections 1 and 5).
--
--          Kf1,Cf1                mesh Km(thp)                Kf2,Cf2
--   motor ~~~~~~~~ pinion (Xp,Yp,thp) ====== gear (Xg,Yg,thg) ~~~~~~~~ load (brake T2)
--   thf1            |Ks,Cs  |Ks,Cs          |Ks,Cs  |Ks,Cs            thf2
--                 inner1  inner2          inner3  inner4      (Xsj, Ysj: race + journal)
--                   #b1     #b2             #b3     #b4       (6304, 6304, 6207, 6207)
--                 outer1  outer2          outer3  outer4      (Xhj, Yhj: race + housing)
--                   |Kh,Ch  |Kh,Ch          |Kh,Ch  |Kh,Ch
--                  ///     ///             ///     ///
--
-- The paper's equations (physics.md 1, signs restored) and the lines that realise them:
--   (1)-(2)  inner race j, x/y:  Msj Xsj'' + Csj(Xsj' - Xb') + Ksj(Xsj - Xb) + fxj = 0
--            -> body "inner<j>", spring "support<j>_x/_y" (Ks, Cs), ball_bearing "bearing<j>"
--   (3)-(4)  outer race j, x/y:  Mhj Xhj'' + Chj Xhj' + Khj Xhj - fxj = 0
--            -> body "outer<j>", spring "mount<j>_x/_y" (Kh, Ch), ball_bearing "bearing<j>"
--   (5)-(6)  pinion x/y:  Mp Xp'' + sum_j=1,2 [Ks(Xp - Xsj) + Cs(Xp' - Xsj')] = Fx,p
--            -> body "pinion", springs "support1/2_*", gear_mesh "mesh" (Fx,p = -Fm sin a0, ...)
--   (7)-(8)  gear x/y:    Mg Xg'' + sum_j=3,4 [...] = Fx,g -> body "gear", "support3/4_*", "mesh"
--   (9)      pinion rotation: Ip thp'' - Kf1(thf1 - thp) - Cf1(thf1' - thp') = -Fm Rbp
--            -> shaft "input_shaft", gear_mesh "mesh"
--   (10)     gear rotation:   Ig thg'' - Kf2(thf2 - thg) - Cf2(...) = -Fm Rbg  (both angles ccw)
--            -> shaft "output_shaft", gear_mesh "mesh"
--   (11)     motor: If1 thf1'' + Kf1(thf1 - thp) + Cf1(...) = T1 -> body "motor", motor "drive"
--   (12)     load:  If2 thf2'' + Kf2(thf2 - thg) + Cf2(...) = T2 -> body "load", force "brake"
-- Ball contacts (fxj, fyj), cage kinematics and defects: ball_bearing (physics.md 3); mesh
-- stiffness, deflection along n = (sin a0, cos a0), contact loss and spall: gear_mesh (2).
--
--   hertz run models/gearbox_24dof.lua --set defect=outer --out outer.csv
--   hertz freqs models/gearbox_24dof.lua
local bearings = require "bearings"
local machine = require "machine"
model "gearbox_24dof"

-- operating point and faults: these names are an interface scripts rely on
local speed    = param{name = "speed_rpm", default = 1500, unit = "rpm", min = 1, doc = "motor speed"}
local load     = param{name = "load_Nm", default = 20, unit = "N*m", min = 0, doc = "brake torque T2 (paper: 20-70)"}
local defect   = param{name = "defect", default = "none", choices = {"none", "outer", "inner", "ball"},
                       doc = "localized bearing defect"}
local dbearing = param{name = "defect_bearing", default = 1, min = 1, max = 4, integer = true, doc = "which bearing (1-2: 6304 pinion shaft, 3-4: 6207 gear shaft)"}
local dwidth   = param{name = "defect_width_mm", default = 0.3, unit = "mm", min = 0, doc = "defect width Wd (Table 5)"}
local ddepth   = param{name = "defect_depth_mm", default = 1.0, unit = "mm", min = 0, doc = "defect depth H (Table 5)"}
local dangle   = param{name = "defect_angle_deg", default = -110, unit = "deg",
                       doc = "defect centre; the default -110 is the load zone of bearings 1-2 and becomes 70 for bearings 3-4"}
local dprofile = param{name = "defect_profile", default = "rect", choices = {"rect", "halfsine"}, doc = "drop across the pit"}
local spall    = param{name = "spall", default = false, doc = "tooth spall on pinion tooth 1"}
local swidth   = param{name = "spall_width_mm", default = 25, unit = "mm", min = 0, doc = "spall width Ws (Table 7: the full 25 mm)"}
local sdepth   = param{name = "spall_depth_mm", default = 1, unit = "mm", min = 0, doc = "spall depth h"}
local slength  = param{name = "spall_length_mm", default = 2, unit = "mm", min = 0, doc = "spall length S along the profile"}
local mesh_k   = param{name = "mesh_stiffness", default = "tvms", choices = {"tvms", "mean"},
                       doc = "tvms: the time-varying mesh stiffness; mean: frozen at its healthy mean (no mesh excitation, no spall)"}
local sensor   = param{name = "sensor", default = "1y", choices = {"1x", "1y", "2x", "2y", "3x", "3y", "4x", "4y"},
                       doc = "the `sensor` channel: housing number and direction (acceleration, m/s^2)"}
local btype    = param{name = "bearing_type", default = "ball", choices = {"ball", "roller"},
                       doc = "ball: 6304/6207 (the paper's); roller: NU304/NU207 of the same envelopes"}

-- reference parameter set, physics.md 5 (* = chosen, the reference paper (Zeng et al. 2025) gives none)
local E, nu         = param{name = "E", default = 206e9, unit = "Pa"}, param{name = "nu", default = 0.3}
local clearance     = param{name = "clearance_um", default = 10, unit = "um", min = 0, doc = "bearing diametral clearance*"}
local zeta_b        = param{name = "bearing_zeta", default = 0.05, min = 0, doc = "ball contact damping ratio at 5 um*"}
local zeta_m        = param{name = "mesh_zeta", default = 0.07, min = 0, doc = "mesh damping ratio*"}
local Ks            = param{name = "Ks", default = 8e6, unit = "N/m", min = 0, doc = "shaft to inner race stiffness"}
local Cs            = param{name = "Cs", default = 300, unit = "N*s/m", min = 0, doc = "shaft to inner race damping"}
local Kh            = param{name = "Kh", default = 5e6, unit = "N/m", min = 0, doc = "housing to ground stiffness"}
local Ch            = param{name = "Ch", default = 100, unit = "N*s/m", min = 0, doc = "housing to ground damping"}
local Kf1           = param{name = "Kf1", default = 1e4, unit = "N*m/rad", min = 0, doc = "motor-pinion shaft*"}
local Cf1           = param{name = "Cf1", default = 0.06, unit = "N*m*s/rad", min = 0}
local Kf2           = param{name = "Kf2", default = 5e4, unit = "N*m/rad", min = 0, doc = "gear-load shaft*"}
local Cf2           = param{name = "Cf2", default = 1.5, unit = "N*m*s/rad", min = 0}
local Dm            = param{name = "motor_slope", default = 2.0, unit = "N*m*s/rad", min = 0, doc = "motor torque-speed slope*"}
-- signals that look measured (physics.md 12), off by default: the paper's results stand
local sr            = machine.shaft_rate_params()   -- unbalance_g_mm, misalignment_um
local slip          = param{name = "slip", default = 0, min = 0, max = 0.2, doc = "RMS random cage-speed fluctuation of every bearing"}
local seed          = param{name = "seed", default = 1, min = 0, doc = "seed of the random slip"}

-- gears (Table 1)
local m, z1, z2, a0 = mm(1.5), 23, 84, deg(20)
local rbp, rbg = 0.5 * m * z1 * math.cos(a0), 0.5 * m * z2 * math.cos(a0)
local T2 = load
local T1 = T2 * rbp / rbg                               -- physics.md 4

local pinion = body{name = "pinion", dofs = {"x", "y", "theta"}, mass = 0.14, inertia = 3.8e-5}
local gear   = body{name = "gear",   dofs = {"x", "y", "theta"}, mass = 2.2,  inertia = 4.8e-3}
local motor_rotor = body{name = "motor", dofs = {"theta"}, inertia = 2e-3}    -- thf1
local load_rotor  = body{name = "load",  dofs = {"theta"}, inertia = 2e-2}    -- thf2

shaft{name = "input_shaft",  a = motor_rotor.theta, b = pinion.theta, k = Kf1, c = Cf1}
shaft{name = "output_shaft", a = gear.theta, b = load_rotor.theta, k = Kf2, c = Cf2}
motor{name = "drive", dof = motor_rotor.theta, torque = T1, slope = Dm, speed = rpm(speed)}
force{name = "brake", dof = load_rotor.theta, value = T2}   -- the gear turns negatively: +T2 opposes it
-- unbalance on both shafts, the coupling's misalignment on the input (motor) side
machine.shaft_rate{name = "pinion", body = pinion, shaft = pinion.theta,
                   unbalance_g_mm = sr.unbalance_g_mm, misalignment_um = sr.misalignment_um}
machine.shaft_rate{name = "gear", body = gear, shaft = gear.theta, unbalance_g_mm = sr.unbalance_g_mm, phase = 1.0}

local spalls = {}
if spall then
  spalls = {{member = "pinion", tooth = 1, width = mm(swidth), depth = mm(sdepth), length = mm(slength)}}
end
gear_mesh{name = "mesh", pinion = pinion, gear = gear, module = m, z_pinion = z1, z_gear = z2,
          pressure_angle = a0, width = mm(25), bore_pinion = mm(10), bore_gear = mm(17.5),
          E = E, nu = nu, damping_ratio = zeta_m, spalls = spalls,
          constant_stiffness = (mesh_k == "mean"),
          loaded_flank = "ccw"} -- the paper's one-sided contact: a spalled pair parts freely

-- the load zone: the mesh pushes the pinion along -n (phi ~ -110 deg), the gear along +n (70 deg)
if dbearing >= 3 and dangle == -110 then dangle = 70 end
local bearing_type = {"6304", "6304", "6207", "6207"}
local race_mass    = {0.05, 0.05, 0.10, 0.10}
local housings = {}
for j = 1, 4 do
  local carrier = j <= 2 and pinion or gear
  local inner = body{name = "inner" .. j, dofs = {"x", "y"}, mass = race_mass[j]}
  local outer = body{name = "outer" .. j, dofs = {"x", "y"}, mass = 0.5}
  spring{name = "support" .. j .. "_x", a = carrier.x, b = inner.x, k = Ks, c = Cs}
  spring{name = "support" .. j .. "_y", a = carrier.y, b = inner.y, k = Ks, c = Cs}
  spring{name = "mount" .. j .. "_x", a = outer.x, k = Kh, c = Ch}
  spring{name = "mount" .. j .. "_y", a = outer.y, k = Kh, c = Ch}
  local defects = {}
  if defect ~= "none" and j == dbearing then
    defects = {{race = defect, width = mm(dwidth), depth = mm(ddepth), angle = deg(dangle), profile = dprofile}}
  end
  local construct = btype == "roller" and roller_bearing or ball_bearing
  construct(bearings.with(bearings.as(bearing_type[j], btype), {name = "bearing" .. j, inner = inner, outer = outer,
    shaft = carrier.theta, clearance = um(clearance), zeta = zeta_b, E = E, nu = nu, defects = defects,
    slip = slip, seed = seed}))
  housings[j] = outer
end

-- start at speed, at the operating point: the static equilibrium about the nominal speeds (shaft
-- twists, mesh deflection, bearing and housing deflections; `hertz static`, physics.md 14.2), so
-- settling is short (the 40 ms sensor RMS is within 1 % of its steady value after the first 42 ms)
local w = rpm(speed)
initial{dof = motor_rotor.theta, vel = w}
initial{dof = pinion.theta, vel = w}
initial{dof = gear.theta, vel = -w * rbp / rbg}
initial{dof = load_rotor.theta, vel = -w * rbp / rbg}
simulation{t_end = 1.0, settle = 0.2, fs = 20000, start = "static"}

for j = 1, 4 do
  channel{name = "h" .. j .. "_acc_x", dof = housings[j].x, quantity = "acceleration"}
  channel{name = "h" .. j .. "_acc_y", dof = housings[j].y, quantity = "acceleration"}
end
channel{name = "mesh_force", element = "mesh", output = "force"}
channel{name = "mesh_stiffness", element = "mesh", output = "stiffness"}
channel{name = "pinion_speed", dof = pinion.theta, quantity = "velocity"}
channel{name = "gear_speed", dof = gear.theta, quantity = "velocity"}
local sj, saxis = tonumber(sensor:sub(1, 1)), sensor:sub(2, 2)
channel{name = "sensor", dof = housings[sj][saxis], quantity = "acceleration"}
