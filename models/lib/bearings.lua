-- Bearing presets: geometry of common deep-groove ball bearings, in SI units.
--
--   local bearings = require "bearings"
--   ball_bearing(bearings.with("6205", {name = "b1", inner = shaft, outer = housing,
--                                       shaft = shaft.theta, clearance = um(10)}))
--
-- Add your own with bearings.define{name=..., n_balls=..., ball_diameter=..., pitch_diameter=...}.
-- Groove factors default to 0.52 (physics.md 3.1; the seed gives none).
local M = {}

local presets = {
  -- the seed's pinion-shaft bearings (Zeng et al. 2025, Table 2)
  ["6304"] = {bore = 20e-3, outer_diameter = 52e-3, width = 15e-3,
              n_balls = 9, ball_diameter = 8.0e-3, pitch_diameter = 36e-3},
  -- the seed's gear-shaft bearings (Table 3)
  ["6207"] = {bore = 35e-3, outer_diameter = 72e-3, width = 17e-3,
              n_balls = 9, ball_diameter = 9.2e-3, pitch_diameter = 53.5e-3},
  -- the bearing of the most used public bearing-fault test rigs
  ["6205"] = {bore = 25e-3, outer_diameter = 52e-3, width = 15e-3,
              n_balls = 9, ball_diameter = 7.94e-3, pitch_diameter = 39.04e-3},
}

-- the geometry keys ball_bearing{} accepts
local element_keys = {n_balls = true, ball_diameter = true, pitch_diameter = true,
                      contact_angle = true, fi = true, fo = true}

function M.define(p)
  assert(type(p.name) == "string", "bearings.define: 'name' is required")
  for _, k in ipairs{"n_balls", "ball_diameter", "pitch_diameter"} do
    assert(type(p[k]) == "number", "bearings.define: '" .. k .. "' is required")
  end
  presets[p.name] = p
end

function M.get(name)
  local p = presets[name]
  if not p then
    local known = {}
    for k in pairs(presets) do known[#known + 1] = k end
    table.sort(known)
    error("unknown bearing '" .. tostring(name) .. "' (known: " .. table.concat(known, ", ") .. ")", 2)
  end
  return p
end

function M.names()
  local known = {}
  for k in pairs(presets) do known[#known + 1] = k end
  table.sort(known)
  return known
end

-- The preset's geometry merged with the caller's element parameters (the caller wins).
function M.with(name, params)
  local out = {}
  for k, v in pairs(M.get(name)) do
    if element_keys[k] then out[k] = v end
  end
  for k, v in pairs(params) do out[k] = v end
  return out
end

return M
