-- A mass on a spring whose parameters are named like the dataset's own columns and attributes
-- (fault, status, samples, message, case, model, fs), a fault selector and a flag: a sweep stores
-- them as param.NAME beside the columns.  Negative damping makes a case blow up.
model "collide"
local fault = param{name = "fault", default = "none", choices = {"none", "crack"}}
param{name = "status", default = "fine"}
param{name = "samples", default = 3}
param{name = "message", default = "hello, world"}
param{name = "case", default = 7}
param{name = "model", default = "m1"}
param{name = "fs", default = 1.5, unit = "Hz"}
local spall = param{name = "spall", default = false}
local c = param{name = "c", default = 2.0, unit = "N*s/m"}
local m = body{name = "m", dofs = {"x"}, mass = 1}
spring{name = "s", a = m.x, k = 1e4, c = c}
initial{dof = m.x, disp = 1e-3}
simulation{t_end = 0.05, fs = 1000}
channel{name = "x", dof = m.x}
