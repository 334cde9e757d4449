-- A bearing at a state that exercises every Jacobian term: inner and outer races moving, the
-- shaft turning, balls in and out of contact, balls inside an outer-race, an inner-race and a
-- ball defect (smooth or rect profile).
local bearings = require "bearings"
model "bearing_jac"
local profile = param{name = "profile", default = "halfsine", choices = {"halfsine", "rect", "edge"}}
local ecc = param{name = "ecc_um", default = 0, unit = "um", doc = "the inner raceway's eccentricity"}
local wavy = param{name = "wavy_um", default = 0, unit = "um", doc = "RMS waviness of both races and the balls"}
local th0 = 0.7                         -- initial shaft angle
local g = bearings.get("6304")
local cage = 0.5 * (1 - g.ball_diameter / g.pitch_diameter)
local spin = g.pitch_diameter / (2 * g.ball_diameter) * (1 - (g.ball_diameter / g.pitch_diameter)^2)
local phase = deg(-95)
local phi = function(i) return cage * th0 + phase + 2 * math.pi * (i - 1) / g.n_balls end
local w = mm(1.5)
local shaft = body{name = "shaft", dofs = {"x", "y", "theta"}, mass = 0.3, inertia = 1e-4}
local house = body{name = "house", dofs = {"x", "y"}, mass = 0.5}
ball_bearing(bearings.with("6304", {name = "b", inner = shaft, outer = house, shaft = shaft.theta,
  clearance = um(4), cage_phase = phase, eccentricity = um(ecc), eccentricity_phase = 0.4,
  waviness_outer = um(wavy), waviness_inner = um(wavy), waviness_ball = um(wavy), waviness_orders = 40, defects = {
    -- ball 1 a third of the way into an outer-race pit
    {race = "outer", width = w, depth = mm(1), angle = phi(1) + 0.3 * w / (g.pitch_diameter + g.ball_diameter), profile = profile},
    -- ball 2 inside an inner-race pit (which turns with the shaft)
    {race = "inner", width = w, depth = mm(1), angle = phi(2) - th0 - 0.2 * w / (g.pitch_diameter - g.ball_diameter), profile = profile},
    -- ball 9's pit facing the outer race
    {race = "ball", ball = 9, width = w, depth = mm(1), angle = -spin * th0 + 0.1 * w / g.ball_diameter, profile = profile},
  }}))
initial{dof = shaft.y, disp = um(-22), vel = -0.01}
initial{dof = shaft.x, disp = um(3), vel = 0.004}
initial{dof = house.y, disp = um(1.5), vel = 0.002}
initial{dof = house.x, disp = um(-1), vel = -0.003}
initial{dof = shaft.theta, disp = th0, vel = 150}
