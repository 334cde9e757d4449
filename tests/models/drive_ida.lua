-- A drive held at a prescribed speed (algebraic constraint) turns a load inertia through a
-- flexible shaft against a brake torque.  In steady state the drive supplies the brake torque.
model "drive_ida"
local speed = param{name = "speed_rpm", default = 600, unit = "rpm"}
local load  = param{name = "load_Nm", default = 5.0, unit = "N*m"}
local motor = body{name = "motor", dofs = {"theta"}, inertia = 1e-3}
local rotor = body{name = "rotor", dofs = {"theta"}, inertia = 4e-3}
prescribed_speed{name = "drive", dof = motor.theta, speed = rpm(speed)}
shaft{name = "coupling", a = motor.theta, b = rotor.theta, k = 2e3, c = 0.5}
force{name = "brake", dof = rotor.theta, value = -load}
initial{dof = motor.theta, vel = rpm(speed)}
initial{dof = rotor.theta, vel = rpm(speed)}
simulation{t_end = 0.2, settle = 0.5, fs = 2000}
channel{name = "drive_torque", element = "drive", output = "force"}
channel{name = "twist", element = "coupling", output = "deflection"}
channel{name = "rotor_speed", dof = rotor.theta, quantity = "velocity"}
