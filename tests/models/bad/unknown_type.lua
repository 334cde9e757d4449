model "unknown_type"
local m = body{name = "m", dofs = {"x"}, mass = 1}
gearbox{a = m.x}
