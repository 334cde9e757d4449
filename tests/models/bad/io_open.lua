model "io"
local f = io.open("/etc/passwd")
