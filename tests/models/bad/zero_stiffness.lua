model "zero_k"
local m = body{name = "m", dofs = {"x"}, mass = 1}
spring{name = "s1", a = m.x, k = 0}
