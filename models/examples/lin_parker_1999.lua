-- The example planetary set of Lin & Parker 1999 (J. Vib. Acoust. 121:316-321) at zero speed and
-- constant mesh stiffness, for modal checks (physics.md 13).  Every physical parameter is declared
-- under the names below, so that other published sets can be checked with --set.
--
--                     ring (x, y, u_r)  --k_r, k_ru-- ground
--                    /   k_rp (per planet, cw faces; both meshes linear, two-sided)
--   planet n (x, y, u_p) on its pin (k_p) at r_c, psi_n = 2 pi (n - 1) / N on the carrier
--                    \   k_sp (ccw faces)
--                     sun (x, y, u_s)   --k_s, k_su-- ground
--   carrier (x, y, u_c) --k_c, k_cu-- ground
--
-- Rotations are DOFs theta; Lin & Parker's u = r theta, so I/r^2 (kg) and the torsional k_ju
-- (N/m on u) become I = Ir2 r^2 and k = k_ju r^2.  A torsional stiffness 0 means no spring.
--
--   hertz modes models/examples/lin_parker_1999.lua --set planets=4
model "lin_parker_1999"

local planets = param{name = "planets", default = 3, min = 3, max = 8, doc = "number of equally spaced planets N"}
local m_s   = param{name = "m_s", default = 0.4, unit = "kg", min = 0, doc = "sun mass"}
local m_r   = param{name = "m_r", default = 2.35, unit = "kg", min = 0, doc = "ring mass"}
local m_c   = param{name = "m_c", default = 5.43, unit = "kg", min = 0, doc = "carrier mass"}
local m_p   = param{name = "m_p", default = 0.66, unit = "kg", min = 0, doc = "planet mass"}
local Ir2_s = param{name = "Ir2_s", default = 0.39, unit = "kg", min = 0, doc = "sun I/r^2 (r: base radius)"}
local Ir2_r = param{name = "Ir2_r", default = 3.00, unit = "kg", min = 0, doc = "ring I/r^2 (r: base radius)"}
local Ir2_c = param{name = "Ir2_c", default = 6.29, unit = "kg", min = 0, doc = "carrier I/r^2 (r: r_c)"}
local Ir2_p = param{name = "Ir2_p", default = 0.61, unit = "kg", min = 0, doc = "planet I/r^2 (r: base radius)"}
local rb_s  = param{name = "rb_s", default = 0.0387, unit = "m", min = 0, doc = "sun base radius (77.4 mm diameter)"}
local rb_r  = param{name = "rb_r", default = 0.1375, unit = "m", min = 0, doc = "ring base radius (275 mm diameter)"}
local rb_p  = param{name = "rb_p", default = 0.0500, unit = "m", min = 0, doc = "planet base radius (100 mm diameter)"}
local r_c   = param{name = "r_c", default = 0.0884, unit = "m", min = 0, doc = "carrier radius (pin circle, 176.8 mm diameter)"}
local k_sp  = param{name = "k_sp", default = 5e8, unit = "N/m", min = 0, doc = "sun-planet mesh stiffness"}
local k_rp  = param{name = "k_rp", default = 5e8, unit = "N/m", min = 0, doc = "ring-planet mesh stiffness"}
local k_s   = param{name = "k_s", default = 1e8, unit = "N/m", min = 0, doc = "sun bearing, translation"}
local k_r   = param{name = "k_r", default = 1e8, unit = "N/m", min = 0, doc = "ring support, translation"}
local k_c   = param{name = "k_c", default = 1e8, unit = "N/m", min = 0, doc = "carrier bearing, translation"}
local k_p   = param{name = "k_p", default = 1e8, unit = "N/m", min = 0, doc = "planet bearing"}
local k_su  = param{name = "k_su", default = 0, unit = "N/m", min = 0, doc = "sun torsion (on u = r theta)"}
local k_ru  = param{name = "k_ru", default = 1e9, unit = "N/m", min = 0, doc = "ring torsion (on u = r theta)"}
local k_cu  = param{name = "k_cu", default = 0, unit = "N/m", min = 0, doc = "carrier torsion (on u = r theta)"}
local alpha = param{name = "pressure_angle_deg", default = 24.6, unit = "deg", min = 10, max = 35,
                    doc = "operating pressure angle of both meshes"}

local a0 = deg(alpha)
local function member(name, m, Ir2, r)
  return body{name = name, dofs = {"x", "y", "theta"}, mass = m, inertia = Ir2 * r * r}
end
local sun     = member("sun", m_s, Ir2_s, rb_s)
local ring    = member("ring", m_r, Ir2_r, rb_r)
local carrier = member("carrier", m_c, Ir2_c, r_c)
local function support(b, k, ku, r)
  spring{name = b.name .. "_kx", a = b.x, k = k}
  spring{name = b.name .. "_ky", a = b.y, k = k}
  if ku > 0 then shaft{name = b.name .. "_ku", a = b.theta, k = ku * r * r} end
end
support(sun, k_s, k_su, rb_s)
support(ring, k_r, k_ru, rb_r)
support(carrier, k_c, k_cu, r_c)

-- nominal tooth geometry, only for the element's bookkeeping (its mesh frequency): the kinematics use
-- the base radii, and a constant-stiffness mesh does not check the count against the undercut limit
local module = mm(3)
local function teeth(rb) return math.max(12, math.floor(2 * rb / (module * math.cos(a0)) + 0.5)) end
for n = 1, planets do
  local psi = 2 * math.pi * (n - 1) / planets
  local p = member("planet" .. n, m_p, Ir2_p, rb_p)
  pin{name = "pin" .. n, a = carrier, turn = carrier.theta, b = p, radius = r_c, angle = psi, k = k_p}
  gear_mesh{name = "sun_planet" .. n, pinion = sun, gear = p, module = module, z_pinion = teeth(rb_s),
            z_gear = teeth(rb_p), pressure_angle = a0, centre_angle = psi, stiffness = k_sp,
            base_radius_pinion = rb_s, base_radius_gear = rb_p, damping = 0, linear = true}
  gear_mesh{name = "ring_planet" .. n, pinion = p, gear = ring, internal = true, module = module,
            z_pinion = teeth(rb_p), z_gear = teeth(rb_r), pressure_angle = a0, centre_angle = psi + math.pi,
            stiffness = k_rp, base_radius_pinion = rb_p, base_radius_gear = rb_r, damping = 0,
            loaded_flank = "cw", linear = true}
end
simulation{t_end = 0.01, fs = 10000}
channel{name = "sun_speed", dof = sun.theta, quantity = "velocity"}
