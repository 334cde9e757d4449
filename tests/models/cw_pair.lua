-- A gear pair whose pinion is driven clockwise by a torque, the gear braked: one-sided contact on
-- the ccw faces never touches; `flank` picks the faces ("default": the element's own, auto).
model "cw_pair"
local flank = param{name = "flank", default = "ccw", choices = {"ccw", "cw", "auto", "default"}}
local p = body{name = "pinion", dofs = {"x", "y", "theta"}, mass = 0.14, inertia = 3.8e-5}
local g = body{name = "gear", dofs = {"x", "y", "theta"}, mass = 2.2, inertia = 4.8e-3}
for _, b in ipairs{p, g} do
  spring{a = b.x, k = 8e6, c = 100}
  spring{a = b.y, k = 8e6, c = 100}
end
force{name = "drive", dof = p.theta, value = -0.5}
force{name = "brake", dof = g.theta, value = 0.5 * 84 / 23}
gear_mesh{name = "cw_mesh", pinion = p, gear = g, module = mm(1.5), z_pinion = 23, z_gear = 84,
          width = mm(25), bore_pinion = mm(10), bore_gear = mm(17.5), loaded_flank = flank ~= "default" and flank or nil,
          constant_stiffness = true}
simulation{t_end = 0.005, fs = 10000}
channel{name = "force", element = "cw_mesh", output = "load"}
