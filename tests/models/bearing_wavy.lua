-- One ball between an outer race in ground with waviness (physics.md 15.4) and a ring on a body;
-- the shaft turns at `speed` (its angle is speed * t).  The channels are the force on the outer race.
local bearings = require "bearings"
model "bearing_wavy"
local w = param{name = "wavy_um", default = 0.5, unit = "um"}
local L = param{name = "orders", default = 24}
local pit = param{name = "pit_mm", default = 0, unit = "mm", doc = "an edge-profile pit on the outer race at 0 rad"}
local ring = body{name = "ring", dofs = {"x", "y"}, mass = 0.2}
ball_bearing(bearings.with("6205", {name = "b", inner = ring, speed = 150, clearance = 0, n_balls = 1,
                                    waviness_outer = um(w), waviness_orders = L,
                                    defects = pit > 0 and {{race = "outer", width = mm(pit), depth = mm(1),
                                                            angle = 0, profile = "edge"}} or {}}))
channel{name = "fx", element = "b", output = "fx"}
channel{name = "fy", element = "b", output = "fy"}
