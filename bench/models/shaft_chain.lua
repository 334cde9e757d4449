-- A model generator for scaling benchmarks: a flexible shaft of N nodes (x, y, theta each),
-- neighbours joined by bending springs and torsional shafts, every 4th node on a 6205 ball
-- bearing in its own housing, driven at one end, loaded in the middle.  DOFs = 3N + 2 ceil(N/4).
--   hertz check bench/models/shaft_chain.lua --set nodes=30
--   nodes = 2858 gives 10,003 DOF
local bearings = require "bearings"
model "shaft_chain"
local N     = param{name = "nodes", default = 8, min = 2, max = 100000, doc = "shaft nodes"}
local speed = param{name = "speed_rpm", default = 1500, unit = "rpm"}
local load  = param{name = "load_N", default = 500, unit = "N"}
local every = param{name = "bearing_every", default = 4, min = 1, doc = "a bearing at every k-th node"}

local nodes = {}
for i = 1, N do
  nodes[i] = body{name = "n" .. i, dofs = {"x", "y", "theta"}, mass = 0.2, inertia = 1e-4}
  initial{dof = nodes[i].theta, vel = rpm(speed)}
  if i > 1 then
    spring{a = nodes[i - 1].x, b = nodes[i].x, k = 2e7, c = 50}
    spring{a = nodes[i - 1].y, b = nodes[i].y, k = 2e7, c = 50}
    shaft{a = nodes[i - 1].theta, b = nodes[i].theta, k = 5e3, c = 0.05}
  end
  if (i - 1) % every == 0 then
    local h = body{name = "h" .. i, dofs = {"x", "y"}, mass = 0.5}
    spring{a = h.x, k = 5e6, c = 100}
    spring{a = h.y, k = 5e6, c = 100}
    ball_bearing(bearings.with("6205", {name = "b" .. i, inner = nodes[i], outer = h,
                                        shaft = nodes[i].theta, clearance = um(5)}))
  end
end
motor{name = "drive", dof = nodes[1].theta, torque = 0, slope = 1.0, speed = rpm(speed)}
force{name = "load", dof = nodes[math.max(1, N // 2)].y, value = -load}
simulation{t_end = 0.01, settle = 0, fs = 10000}
channel{name = "sensor", dof = "h1.y", quantity = "acceleration"}
