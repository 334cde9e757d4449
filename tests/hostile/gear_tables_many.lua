-- many legal gear meshes, each with large stiffness tables (19/1999 teeth and a gear spall: the
-- table repeats after 1999 pinion teeth, ~95 MiB a mesh): together more than the model's memory
-- budget; the element that would exceed it is named
model "tables"
local p = body{name = "pinion", dofs = {"x", "y", "theta"}, mass = 0.1, inertia = 1e-5}
local g = body{name = "gear", dofs = {"x", "y", "theta"}, mass = 1, inertia = 1e-3}
for i = 1, 100 do
  gear_mesh{name = "mesh" .. i, pinion = p, gear = g, module = mm(1.5), z_pinion = 19, z_gear = 1999,
            width = mm(25), bore_pinion = mm(8), bore_gear = mm(17.5),
            spalls = {{member = "gear", tooth = 1, width = mm(5), depth = mm(1), length = mm(2)}}}
end
