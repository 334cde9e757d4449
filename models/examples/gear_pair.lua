-- A spur gear pair on flexible supports, driven by a motor through a shaft, braked by a load:
-- the reference paper's gear pair (Zeng et al. 2025, Table 1; physics.md section 5).
--
--   motor --Kf1-- pinion ==mesh== gear --Kf2-- load
--   pinion and gear each on springs (Ks, Cs) to ground in x and y.
--
--   hertz tvms models/examples/gear_pair.lua --out tvms.csv
--   hertz run  models/examples/gear_pair.lua --set spall=true --out pair.csv
model "gear_pair"

local speed   = param{name = "speed_rpm", default = 1500, unit = "rpm", min = 1, doc = "motor speed"}
local load    = param{name = "load_Nm", default = 20, unit = "N*m", min = 0, doc = "brake torque on the gear shaft"}
local spall   = param{name = "spall", default = false, doc = "spall on pinion tooth 1"}
local sp_w    = param{name = "spall_width_mm", default = 25, unit = "mm", min = 0, doc = "spall width across the face"}
local sp_h    = param{name = "spall_depth_mm", default = 1, unit = "mm", min = 0, doc = "spall depth"}
local sp_l    = param{name = "spall_length_mm", default = 2, unit = "mm", min = 0, doc = "spall length along the profile"}
local zeta    = param{name = "mesh_zeta", default = 0.07, min = 0, doc = "mesh damping ratio"}
local backlash = param{name = "backlash_um", default = -1, unit = "um",
                       doc = "backlash along the line of action; negative: none (one-sided contact)"}

local z1, z2, m, a0 = 23, 84, mm(1.5), deg(20)
local rbp, rbg = 0.5 * m * z1 * math.cos(a0), 0.5 * m * z2 * math.cos(a0)
local T2 = load
local T1 = T2 * rbp / rbg           -- physics.md 4

local pinion = body{name = "pinion", dofs = {"x", "y", "theta"}, mass = 0.14, inertia = 3.8e-5}
local gear   = body{name = "gear",   dofs = {"x", "y", "theta"}, mass = 2.2,  inertia = 4.8e-3}
local motor_rotor = body{name = "motor", dofs = {"theta"}, inertia = 2e-3}
local load_rotor  = body{name = "load",  dofs = {"theta"}, inertia = 2e-2}

for _, g in ipairs{pinion, gear} do
  spring{a = g.x, k = 8e6, c = 300}
  spring{a = g.y, k = 8e6, c = 300}
end
shaft{name = "input_shaft",  a = motor_rotor.theta, b = pinion.theta, k = 1e4, c = 0.06}
shaft{name = "output_shaft", a = gear.theta, b = load_rotor.theta, k = 5e4, c = 1.5}
motor{name = "motor_drive", dof = motor_rotor.theta, torque = T1, slope = 2.0, speed = rpm(speed)}
force{name = "brake", dof = load_rotor.theta, value = T2}   -- the gear turns negatively: +T2 opposes it

local spalls = {}
if spall then
  spalls = {{member = "pinion", tooth = 1, width = mm(sp_w), depth = mm(sp_h), length = mm(sp_l)}}
end
gear_mesh{name = "mesh", pinion = pinion, gear = gear, module = m, z_pinion = z1, z_gear = z2,
          pressure_angle = a0, width = mm(25), bore_pinion = mm(10), bore_gear = mm(17.5),
          damping_ratio = zeta, spalls = spalls,
          backlash = backlash >= 0 and um(backlash) or nil,
          loaded_flank = backlash < 0 and "ccw" or nil} -- without backlash: the reference paper's one-sided contact

-- start at speed, at the static equilibrium about it (shaft twists, mesh and support
-- deflections: `hertz static`)
local w = rpm(speed)
initial{dof = motor_rotor.theta, vel = w}
initial{dof = pinion.theta, vel = w}
initial{dof = gear.theta, vel = -w * rbp / rbg}
initial{dof = load_rotor.theta, vel = -w * rbp / rbg}
simulation{t_end = 0.5, settle = 0.2, fs = 20000, start = "static"}

channel{name = "mesh_force", element = "mesh", output = "force"}
channel{name = "mesh_stiffness", element = "mesh", output = "stiffness"}
channel{name = "pinion_y_acc", dof = pinion.y, quantity = "acceleration"}
channel{name = "gear_speed", dof = gear.theta, quantity = "velocity"}
