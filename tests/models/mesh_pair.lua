-- A bare gear pair (no supports but springs) for mesh checks: tooth counts, spall and state as
-- parameters.  Pinion and gear turn as a rigid pair plus a deflection `delta_um` on the mesh.
model "mesh_pair"
local z1 = param{name = "z1", default = 23}
local z2 = param{name = "z2", default = 84}
local m  = param{name = "module_mm", default = 1.5, unit = "mm"}
local ha = param{name = "addendum", default = 1.0}
local fillet = param{name = "fillet", default = "sainsot"}
local root = param{name = "root_angle", default = "generated"}
local spall_w = param{name = "spall_width_mm", default = 0, unit = "mm"}
local spall_l = param{name = "spall_length_mm", default = 2, unit = "mm"}
local spall_h = param{name = "spall_depth_mm", default = 1, unit = "mm"}
local spall_member = param{name = "spall_member", default = "pinion"}
local spall_flank = param{name = "spall_flank", default = "ccw"}
local spall_tooth = param{name = "spall_tooth", default = 1}
local bore1 = param{name = "bore_pinion_mm", default = 10, unit = "mm"}
local constant = param{name = "constant", default = false}
local zeta = param{name = "zeta", default = 0.07}
local backlash = param{name = "backlash_um", default = -1}
local flank = param{name = "loaded_flank", default = "auto", choices = {"auto", "ccw", "cw"},
                    doc = "without backlash: the faces in contact"}
local lagrange = param{name = "lagrange", default = false}
local th0 = param{name = "theta0_deg", default = 5, unit = "deg", doc = "pinion angle"}
local delta = param{name = "delta_um", default = 1.0, unit = "um", doc = "initial mesh deflection"}
local x0 = param{name = "x0_um", default = 0.3, unit = "um"}
local a0 = deg(20)
local rbp, rbg = 0.5 * mm(m) * z1 * math.cos(a0), 0.5 * mm(m) * z2 * math.cos(a0)
local p = body{name = "pinion", dofs = {"x", "y", "theta"}, mass = 0.14, inertia = 3.8e-5}
local g = body{name = "gear", dofs = {"x", "y", "theta"}, mass = 2.2, inertia = 4.8e-3}
for _, b in ipairs{p, g} do
  spring{a = b.x, k = 8e6}
  spring{a = b.y, k = 8e6}
end
local spalls = {}
if spall_w > 0 then
  spalls = {{member = spall_member, tooth = spall_tooth, width = mm(spall_w), depth = mm(spall_h), length = mm(spall_l),
             flank = spall_flank}}
end
gear_mesh{name = "mesh", pinion = p, gear = g, module = mm(m), z_pinion = z1, z_gear = z2,
          addendum = ha, width = mm(25), bore_pinion = mm(bore1), bore_gear = mm(17.5),
          fillet = fillet, root_angle = root, spalls = spalls, constant_stiffness = constant,
          damping_ratio = zeta, lagrange_term = lagrange,
          backlash = backlash >= 0 and um(backlash) or nil,
          loaded_flank = backlash < 0 and flank or nil}
-- pinion at th0 with the deflection delta on the line of action (x and y also displaced)
initial{dof = p.theta, disp = deg(th0) + (um(delta) - um(x0) * math.sin(a0)) / rbp, vel = 0.3}
initial{dof = p.x, disp = um(x0), vel = 0.01}
initial{dof = g.y, vel = -0.004}
initial{dof = g.theta, disp = -deg(th0) * rbp / rbg, vel = -0.3 * rbp / rbg}
simulation{t_end = 0.05, fs = 20000}
channel{name = "E", quantity = "energy"}
channel{name = "force", element = "mesh", output = "force"}
channel{name = "k", element = "mesh", output = "stiffness"}
channel{name = "flank", element = "mesh", output = "flank"}
