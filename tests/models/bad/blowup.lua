-- A self-excited oscillator (negative damping): grows by e every 100 microseconds until the
-- numbers overflow.  The run must fail with the time and the DOF.
model "blowup"
local m = body{name = "m", dofs = {"x"}, mass = 1}
spring{name = "unstable", a = m.x, k = 1e4, c = -2e4}
initial{dof = m.x, disp = 1e-3}
simulation{t_end = 1.0, fs = 1000}
