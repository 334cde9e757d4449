-- A mass on a spring whose damping a sweep can make negative enough to blow up.
model "sweep_blowup"
local c = param{name = "c", default = 2.0, unit = "N*s/m"}
local m = body{name = "m", dofs = {"x"}, mass = 1}
spring{name = "s", a = m.x, k = 1e4, c = c}
initial{dof = m.x, disp = 1e-3}
simulation{t_end = 0.2, fs = 1000}
channel{name = "x", dof = m.x}
