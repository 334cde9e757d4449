-- A 4-planet stage written from docs/lua.md (sun in, carrier out, ring held on a torsional spring,
-- planets on pins, every body in the fixed frame): the static operating point of a carried set.
-- drive_Nm on the sun's motor, brake_Nm on the carrier; they balance at brake = 4 drive
-- (ratio 1 + z_ring / z_sun = 1 + 72 / 24).
model "planet_set"
local N     = param{name = "planets", default = 4, min = 3, max = 6, doc = "equally spaced planets"}
local rpm_s = param{name = "speed_rpm", default = 1500, unit = "rpm", min = 1, doc = "sun speed"}
local T_s   = param{name = "drive_Nm", default = 20, unit = "N*m", min = 0, doc = "drive torque on the sun"}
local T_c   = param{name = "brake_Nm", default = 80, unit = "N*m", min = 0, doc = "brake torque on the carrier"}
local zs, zp, zr = 24, 24, 72
local m = mm(1.5)
local a = m * (zs + zp) / 2
local ws = rpm(rpm_s)
local wc = ws * zs / (zs + zr)
local wp = wc - (ws - wc) * zs / zp

local sun     = body{name = "sun",     mass = 0.4, inertia = 2e-4, position = {0, 0}}
local ring    = body{name = "ring",    mass = 3.0, inertia = 4e-2, position = {0, 0}}
local carrier = body{name = "carrier", mass = 2.0, inertia = 1e-2, position = {0, 0}}
local motor_r = body{name = "motor_r", dofs = {"theta"}, inertia = 5e-3}
local load_r  = body{name = "load_r",  dofs = {"theta"}, inertia = 2e-2}
for _, b in ipairs({sun, ring, carrier}) do
  spring{name = b.name .. "_kx", a = b.x, k = 1e8, c = 200}
  spring{name = b.name .. "_ky", a = b.y, k = 1e8, c = 200}
end
shaft{name = "ring_ku", a = ring.theta, k = 1e7, c = 50}
for n = 1, N do
  local psi = 2 * math.pi * (n - 1) / N
  local p = body{name = "planet" .. n, mass = 0.3, inertia = 1.2e-4,
                 position = {a * math.cos(psi), a * math.sin(psi)}}
  pin{name = "pin" .. n, a = carrier, turn = carrier.theta, b = p, radius = a, angle = psi, k = 3e8, c = 300}
  gear_mesh{name = "sun_planet" .. n, pinion = sun, gear = p, module = m, z_pinion = zs, z_gear = zp,
            width = mm(20), bore_pinion = mm(8), bore_gear = mm(8), carrier = carrier.theta,
            pinion_phase = psi, constant_stiffness = true}
  gear_mesh{name = "ring_planet" .. n, pinion = p, gear = ring, internal = true, module = m, z_pinion = zp,
            z_gear = zr, width = mm(20), bore_pinion = mm(8), bore_gear = mm(60), carrier = carrier.theta,
            constant_stiffness = true}
  initial{dof = p.theta, vel = wp}
  initial{dof = p.x, vel = -wc * a * math.sin(psi)}
  initial{dof = p.y, vel =  wc * a * math.cos(psi)}
end
shaft{name = "input_shaft",  a = motor_r.theta, b = sun.theta, k = 2e4, c = 0.1}
shaft{name = "output_shaft", a = carrier.theta, b = load_r.theta, k = 1e5, c = 2}
motor{name = "drive", dof = motor_r.theta, torque = T_s, slope = 1, speed = ws}
force{name = "brake", dof = load_r.theta, value = -T_c}
initial{dof = motor_r.theta, vel = ws}
initial{dof = sun.theta, vel = ws}
initial{dof = carrier.theta, vel = wc}
initial{dof = load_r.theta, vel = wc}
simulation{t_end = 0.05, fs = 10000}
channel{name = "carrier_speed", dof = carrier.theta, quantity = "velocity"}
