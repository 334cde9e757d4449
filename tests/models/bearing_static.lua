-- One bearing, outer race fixed, inner race on a journal under a radial load; shaft not turning
-- (ball angles frozen).  For statics (Stribeck), energy and Jacobian checks.
local bearings = require "bearings"
model "bearing_static"
local preset    = param{name = "bearing", default = "6205"}
local load      = param{name = "load_N", default = 2000, unit = "N"}
local clearance = param{name = "clearance_um", default = 0, unit = "um"}
local zeta      = param{name = "zeta", default = 0.05}
local damper    = param{name = "damper", default = 400, unit = "N*s/m"}
local phase     = param{name = "phase_deg", default = -90, unit = "deg", doc = "angle of ball 1"}
local y0        = param{name = "y0_um", default = 0, unit = "um"}
local x0        = param{name = "x0_um", default = 0, unit = "um"}
local profile   = param{name = "profile", default = "none"}
local j = body{name = "journal", dofs = {"x", "y"}, mass = 0.2}
if damper > 0 then  -- a dashpot (with a negligible spring) to let the journal settle
  spring{name = "dash_x", a = j.x, k = 1e-3, c = damper}
  spring{name = "dash_y", a = j.y, k = 1e-3, c = damper}
end
force{name = "load", dof = j.y, value = -load}
local defects = {}
if profile ~= "none" then
  defects = {{race = "outer", width = mm(0.6), depth = mm(1), angle = deg(phase), profile = profile}}
end
ball_bearing(bearings.with(preset, {name = "b", inner = j, speed = 0, cage_phase = deg(phase),
                                    clearance = um(clearance), zeta = zeta, defects = defects}))
initial{dof = j.y, disp = um(y0)}
initial{dof = j.x, disp = um(x0)}
simulation{t_end = 0.3, fs = 2000}
channel{name = "fy", element = "b", output = "fy"}
channel{name = "qmax", element = "b", output = "max_ball_load"}
channel{name = "balls", element = "b", output = "balls_in_contact"}
channel{name = "E", quantity = "energy"}
