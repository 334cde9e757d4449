-- Three undamped masses, a planar body and a torsional branch: energy must be conserved.
model "undamped3"
local a = body{name = "a", dofs = {"x", "y"}, mass = 1.0}
local b = body{name = "b", dofs = {"x", "y", "theta"}, mass = 0.3, inertia = 1e-3}
local c = body{name = "c", dofs = {"x"}, mass = 2.0}
spring{a = a.x, k = 3e4}
spring{a = a.y, k = 1e4}
spring{a = a.x, b = b.x, k = 2e4}
spring{a = a.y, b = b.y, k = 5e3}
spring{a = b.x, b = c.x, k = 7e4}
spring{a = c.x, k = 1e3}
shaft{a = b.theta, k = 20}
initial{dof = a.x, disp = 1e-3}
initial{dof = b.y, vel = 0.05}
initial{dof = b.theta, vel = 2.0}
simulation{t_end = 2.0, fs = 2000}
channel{name = "E", quantity = "energy"}
