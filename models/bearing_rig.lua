-- Bearing test rig: a motor-driven shaft on a test bearing and a support bearing, each outer
-- race in a housing on springs, under a radial load.  The smallest real use of ball_bearing.
--
--   motor ~> shaft (x, y, theta) --Ks--> journal_t (inner race) == test bearing == housing_t --Kh--> ground
--                                --Ks--> journal_s (inner race) == support bearing == housing_s --Kh--> ground
--   radial load on the shaft, downwards (-y): each bearing carries half, its load zone at -90 deg.
--
--   hertz run models/bearing_rig.lua --set defect=inner --out rig.csv
--   hertz freqs models/bearing_rig.lua --set bearing=6205
--
-- Signals that look measured (physics.md 12; all off by default): random slip, unbalance and
-- coupling misalignment on the shaft, a speed fluctuation of the motor, casing modes and an
-- accelerometer between the housing and the `sensor` channel, and a noise floor (`noise_rms`,
-- added by `hertz run` and `hertz sweep` to the `sensor` channel).
--
-- preset = "cwru_de": the widely used public drive-end test rig (docs/datasets.md): a 2 hp
-- induction motor, a 6205-2RS drive-end bearing, 1797-1730 rpm at 0-3 hp of dynamometer load
-- (`motor_load_hp`), EDM pits of 0.007-0.021 in, the accelerometer at 12 o'clock on the motor's
-- drive-end housing, sampled at 12 kHz.
--   hertz run models/bearing_rig.lua --set preset=cwru_de --set motor_load_hp=2 --set defect=inner
--
-- preset = "mfpt": the MFPT bearing-fault rig (docs/realism.md): the `MFPT` bearing (8 balls of
-- 5.969 mm on a 31.623 mm pitch circle), 25 Hz (1500 rpm), a radial load on the test bearing of
-- `radial_load_lbf` (0-300 lbf), sampled at 48,828 Hz, the accelerometer on the test housing.
--   hertz run models/bearing_rig.lua --set preset=mfpt --set radial_load_lbf=200 --set defect=outer
local bearings = require "bearings"
local machine = require "machine"
model "bearing_rig"

local preset    = param{name = "preset", default = "none", choices = {"none", "cwru_de", "mfpt"},
                        doc = "none, or the public drive-end rig (sets the defaults below)"}
local cwru = preset == "cwru_de"
local mfpt = preset == "mfpt"
local LBF = 4.4482216152605  -- N per lbf
local lbf       = param{name = "radial_load_lbf", default = 200, unit = "lbf", min = 0, max = 1000,
                        doc = "mfpt: radial load on the test bearing (0-300 lbf on the rig); sets radial_load_N"}
local hp        = param{name = "motor_load_hp", default = 0, unit = "hp", min = 0, max = 3,
                        doc = "cwru_de: dynamometer load, sets the speed (1797, 1772, 1750, 1730 rpm at 0-3 hp)"}
local function cwru_rpm(h) -- the rig's published speeds, linear between them
  local t = {1797, 1772, 1750, 1730}
  local i = math.min(math.floor(h), 2)
  return t[i + 1] + (t[i + 2] - t[i + 1]) * (h - i)
end
local bearing   = param{name = "bearing", default = mfpt and "MFPT" or "6205", choices = bearings.names(),
                        doc = "bearing preset (models/lib/bearings.lua; its type follows the name; mfpt: MFPT) -- "
                              .. bearings.describe()}
local speed     = param{name = "speed_rpm", default = cwru and cwru_rpm(hp) or 1500, unit = "rpm", min = 1,
                        doc = "shaft speed"}
local load      = param{name = "radial_load_N", default = mfpt and 2 * lbf * LBF + 2.0 * 9.80665 or 1000,
                        unit = "N", min = 0,
                        doc = "radial load on the shaft, shared by the two bearings (mfpt: twice radial_load_lbf "
                              .. "in N, so the test bearing carries it, plus the 2 kg shaft's weight)"}
local defect    = param{name = "defect", default = "none", choices = {"none", "outer", "inner", "ball"},
                        doc = "localized defect on the test bearing"}
local width     = param{name = "defect_width_mm", default = cwru and 0.1778 or mfpt and 0.5 or 0.3, unit = "mm",
                        min = 0, doc = "defect width Wd (cwru_de: 0.1778, 0.3556, 0.5334 = 7, 14, 21 mil; "
                                       .. "mfpt: 0.5, not published, 0.3-0.8 documented)"}
local depth     = param{name = "defect_depth_mm", default = cwru and 0.2794 or mfpt and 0.25 or 1.0, unit = "mm",
                        min = 0, doc = "defect depth H (cwru_de: 0.011 in; mfpt: 0.25)"}
local angle     = param{name = "defect_angle_deg", default = -90, unit = "deg",
                        doc = "defect centre; -90 is the middle of the load zone (outer race)"}
local profile   = param{name = "defect_profile", default = mfpt and "edge" or "rect",
                        choices = {"rect", "halfsine", "step", "edge"},
                        doc = "drop across the pit: rect (a step with C1 edges), halfsine, step (the exact step), "
                              .. "or edge (a gradual entry, re-stressed at the exit edge, physics.md 15.2; mfpt: edge)"}
local clearance = param{name = "clearance_um", default = 10, unit = "um", min = 0, doc = "diametral clearance"}
local zeta      = param{name = "contact_zeta", default = 0.05, min = 0, doc = "ball contact damping ratio at 5 um"}
local btype     = param{name = "bearing_type", default = "auto", choices = {"auto", "ball", "roller"},
                        doc = "auto: the type of the `bearing` preset; ball or roller: the preset of that "
                              .. "type with the same envelope (6205 -> NU205), an error when there is none"}
local slip      = param{name = "slip", default = mfpt and 0.01 or 0, min = 0, max = 0.2,
                        doc = "RMS random fluctuation of the cage speed (fraction; 0.01-0.02 is typical; mfpt: 0.01)"}
local seed      = param{name = "seed", default = 1, min = 0, doc = "seed of the random slip"}
local wavy      = param{name = "waviness_um", default = mfpt and 0.3 or 0, unit = "um", min = 0, max = 5,
                        doc = "RMS waviness and roughness of both bearings' races and balls (physics.md 15.4; "
                              .. "0.05-1 um; mfpt: 0.3)"}
local curv      = param{name = "race_curvature", default = mfpt and 1 or 0, min = 0, max = 1,
                        doc = "1: the pit's drop corrected for the race's curvature (physics.md 3.4; mfpt: 1)"}
local ecc       = param{name = "eccentricity_um", default = mfpt and 4 or 0, unit = "um", min = 0, max = 50,
                        doc = "eccentricity of the test bearing's inner raceway on the shaft (physics.md 15.1; "
                              .. "runout reads twice it; 2-8 um for normal-class bearings; mfpt: 4)"}
local sr        = machine.shaft_rate_params()
local sp_depth  = param{name = "speed_fluctuation", default = 0, min = 0, max = 0.5,
                        doc = "depth of a sinusoidal fluctuation of the motor's speed (fraction)"}
local sp_hz     = param{name = "speed_fluctuation_hz", default = 1, unit = "Hz", min = 0, doc = "its frequency"}
local mode1     = param{name = "casing_mode_hz", default = cwru and 3500 or 0, unit = "Hz", min = 0,
                        doc = "a structural mode between the test housing and the sensor (0: none)"}
local mode2     = param{name = "casing_mode2_hz", default = 0, unit = "Hz", min = 0,
                        doc = "a second one, on top of the first (0: none)"}
local mode_zeta = param{name = "casing_zeta", default = 0.02, min = 0, doc = "damping ratio of the casing modes"}
local sens_f    = param{name = "sensor_resonance_hz", default = cwru and 28000 or 0, unit = "Hz", min = 0,
                        doc = "the accelerometer's mounted resonance (0: an ideal sensor)"}
local sens_zeta = param{name = "sensor_damping", default = 0.03, min = 0, doc = "the accelerometer's damping ratio"}
local aa_hz     = param{name = "antialias_hz", default = cwru and 4800 or 0, unit = "Hz", min = 0,
                        doc = "the acquisition's anti-alias filter on the accelerometer (4th-order Butterworth; 0: none)"}
param{name = "noise_rms", default = cwru and 0.3 or mfpt and 3.0 or 0, unit = "m/s^2", min = 0,
      doc = "absolute noise floor of the sensor channel, added by hertz run and hertz sweep (mfpt: 3.0, the "
            .. "rig's broadband background, docs/realism.md)"}

-- the preset that runs: a preset name selects its own type; a type asked for explicitly selects
-- the preset of that type with the same envelope, and no such preset is an error
local kind = btype == "auto" and bearings.kind(bearing) or btype
local chosen = bearings.counterpart(bearing, kind)
if not chosen then
  local p = bearings.get(bearing)
  error(string.format("bearing = %s, bearing_type = %s: no %s bearing preset has the envelope of %s "
                      .. "(%g x %g x %g mm); bearing_type = auto runs %s itself, a %s bearing",
                      bearing, btype, kind, bearing, p.bore * 1e3, p.outer_diameter * 1e3,
                      p.width * 1e3, bearing, bearings.kind(bearing)))
end
if chosen ~= bearing then
  print(string.format("bearing_type = %s: %s runs as %s, the %s preset of its envelope", btype,
                      bearing, chosen, kind))
end

local hmass     = param{name = "housing_mass_kg", default = mfpt and 4.0 or 0.5, unit = "kg", min = 0.01,
                        doc = "mass of each bearing housing, what the bearing's impacts accelerate "
                              .. "(physics.md 15.3; mfpt: 4, a cast pillow block of its size, 2-8 kg)"}
local Kh        = param{name = "mount_k", default = mfpt and 2e8 or 5e6, unit = "N/m", min = 1,
                        doc = "stiffness of each housing's mount to ground, per direction (physics.md 15.3; "
                              .. "a bolted pillow block 1e8-1e9; mfpt: 2e8)"}
local Ch        = param{name = "mount_c", default = mfpt and 3000 or 200, unit = "N*s/m", min = 0,
                        doc = "damping of each housing's mount, per direction (mfpt: 3000, 5 % of critical)"}
local Ks, Cs = 5e7, 300     -- shaft to journal (inner race), N/m, N*s/m

local shaft = body{name = "shaft", dofs = {"x", "y", "theta"}, mass = 2.0, inertia = 2e-3}
motor{name = "motor", dof = shaft.theta, torque = 0, slope = 2.0, speed = rpm(speed),
      speed_depth = sp_depth, speed_frequency = sp_hz}
machine.shaft_rate{name = "shaft", body = shaft, shaft = shaft.theta,
                   unbalance_g_mm = sr.unbalance_g_mm, misalignment_um = sr.misalignment_um,
                   direction = math.rad(30)}
force{name = "load", dof = shaft.y, value = -load}
initial{dof = shaft.theta, vel = rpm(speed)}

local defects = {}
if defect ~= "none" then
  defects = {{race = defect, width = mm(width), depth = mm(depth), angle = deg(angle),
              profile = profile}}
end

local function station(tag, with_defects)
  local journal = body{name = "journal_" .. tag, dofs = {"x", "y"}, mass = 0.1}
  local housing = body{name = "housing_" .. tag, dofs = {"x", "y"}, mass = hmass}
  spring{name = "shaft_" .. tag .. "_x", a = shaft.x, b = journal.x, k = Ks, c = Cs}
  spring{name = "shaft_" .. tag .. "_y", a = shaft.y, b = journal.y, k = Ks, c = Cs}
  spring{name = "mount_" .. tag .. "_x", a = housing.x, k = Kh, c = Ch}
  spring{name = "mount_" .. tag .. "_y", a = housing.y, k = Kh, c = Ch}
  local construct = kind == "roller" and roller_bearing or ball_bearing
  local p = {name = "bearing_" .. tag, inner = journal, outer = housing, shaft = shaft.theta,
             clearance = um(clearance), zeta = zeta, defects = with_defects and defects or {},
             slip = slip, seed = seed}
  if curv > 0 then p.race_curvature = true end
  if wavy > 0 then
    if kind ~= "ball" then error("waviness_um: the roller bearing has no waviness option; use a ball bearing") end
    p.waviness_outer, p.waviness_inner, p.waviness_ball = um(wavy), um(wavy), um(wavy)
  end
  if with_defects and ecc > 0 then
    if kind ~= "ball" then error("eccentricity_um: the roller bearing has no eccentricity option; use a ball bearing") end
    p.eccentricity = um(ecc)
  end
  construct(bearings.with(chosen, p))
  return journal, housing
end

local _, housing_t = station("test", true)
station("support", false)

-- the transfer path: casing modes stacked on the test housing, the accelerometer on top
local top = housing_t.y
if mode1 > 0 then top = machine.casing_mode{name = "casing1", dof = top, frequency = mode1, damping = mode_zeta} end
if mode2 > 0 then top = machine.casing_mode{name = "casing2", dof = top, frequency = mode2, damping = mode_zeta} end

-- start near the static position so that settling is short
simulation{t_end = 1.0, settle = 0.1, fs = cwru and 12000 or mfpt and 48828 or 20000}

if sens_f > 0 then   -- m/s^2, along the load
  channel{name = "sensor", element = machine.sensor{name = "accelerometer", dof = top, resonance = sens_f,
                                                   damping = sens_zeta, lowpass = aa_hz}, output = "acceleration"}
else
  channel{name = "sensor", dof = top, quantity = "acceleration"}
end
if mode1 > 0 or sens_f > 0 then  -- what the transfer path starts from
  channel{name = "housing_y_acc", dof = housing_t.y, quantity = "acceleration"}
end
channel{name = "housing_x_acc", dof = housing_t.x, quantity = "acceleration"}
channel{name = "shaft_speed", dof = shaft.theta, quantity = "velocity"}
channel{name = "test_fy", element = "bearing_test", output = "fy"}
local re = kind   -- the element's output names: "rollers_in_contact" or "balls_in_contact"
channel{name = "test_balls", element = "bearing_test", output = re .. "s_in_contact"}
channel{name = "test_qmax", element = "bearing_test", output = "max_" .. re .. "_load"}
channel{name = "test_on_defect", element = "bearing_test", output = re .. "s_on_defect"}
