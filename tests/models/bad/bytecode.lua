model "bytecode"
local f, msg = load(string.char(27) .. "Lua")
error(msg, 0)
