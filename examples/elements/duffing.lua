-- A mass on a cubic spring (the Duffing oscillator), with the out-of-tree element of
-- examples/elements/cubic_spring.c.  Run with the plugin's folder in HERTZ_PLUGIN_PATH:
--   HERTZ_PLUGIN_PATH=$PWD hertz run duffing.lua --set amplitude_mm=2 --out duffing.csv
plugin "libcubic_spring.so"
model "duffing"

local mass = param{name = "mass", default = 1.0, unit = "kg", min = 0}
local k1   = param{name = "k1", default = 1e4, unit = "N/m", min = 0}
local k3   = param{name = "k3", default = 1e10, unit = "N/m^3", doc = "cubic stiffness (hardening > 0)"}
local c    = param{name = "c", default = 0, unit = "N*s/m", min = 0}
local amp  = param{name = "amplitude_mm", default = 0.3, unit = "mm", doc = "released from rest at this displacement"}

local m = body{name = "m", dofs = {"x"}, mass = mass}
cubic_spring{name = "duffing", a = m.x, k1 = k1, k3 = k3, c = c}
initial{dof = m.x, disp = mm(amp)}
simulation{t_end = 0.5, fs = 50000}
channel{name = "x", dof = m.x}
channel{name = "force", element = "duffing", output = "force"}
channel{name = "E", quantity = "energy"}
