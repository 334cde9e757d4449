-- One ball bearing whose inner raceway sits eccentric on its shaft (physics.md 15.1): the ring on
-- its shaft body at (x_um, y_um), the outer race in ground, the shaft turning at `speed` (no
-- shaft DOF: its angle is speed * t).  The channels are the bearing's force on the outer race.
local bearings = require "bearings"
model "bearing_ecc"
local e   = param{name = "ecc_um", default = 0, unit = "um"}
local ph  = param{name = "ecc_phase_deg", default = 0, unit = "deg"}
local x   = param{name = "x_um", default = 0, unit = "um"}
local y   = param{name = "y_um", default = -20, unit = "um"}
local ring = body{name = "ring", dofs = {"x", "y"}, mass = 0.2}
ball_bearing(bearings.with("6205", {name = "b", inner = ring, speed = 150, clearance = um(6),
                                    eccentricity = um(e), eccentricity_phase = deg(ph)}))
initial{dof = ring.x, disp = um(x)}
initial{dof = ring.y, disp = um(y)}
channel{name = "fx", element = "b", output = "fx"}
channel{name = "fy", element = "b", output = "fy"}
