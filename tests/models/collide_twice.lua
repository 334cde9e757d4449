-- fault is stored as param.fault in a dataset, and the model also declares param.fault
model "collide_twice"
param{name = "fault", default = "none", choices = {"none", "crack"}}
param{name = "param.fault", default = 1}
local m = body{name = "m", dofs = {"x"}, mass = 1}
spring{name = "s", a = m.x, k = 1e4, c = 2}
initial{dof = m.x, disp = 1e-3}
channel{name = "x", dof = m.x}
