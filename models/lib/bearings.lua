-- Bearing presets: geometry of common deep-groove ball bearings, in SI units.
--
--   local bearings = require "bearings"
--   ball_bearing(bearings.with("6205", {name = "b1", inner = shaft, outer = housing,
--                                       shaft = shaft.theta, clearance = um(10)}))
--
-- Add your own with bearings.define{name=..., n_balls=..., ball_diameter=..., pitch_diameter=...}.
-- Groove factors default to 0.52 (physics.md 3.1; the reference paper (Zeng et al. 2025) gives none).
-- Every preset says where its internal geometry comes from (`source`, bearings.source(name)):
-- catalogues publish the envelope and the load ratings, not the rolling-element set.
local M = {}

local presets = {
  -- the reference paper's pinion-shaft bearings (Zeng et al. 2025, Table 2)
  ["6304"] = {bore = 20e-3, outer_diameter = 52e-3, width = 15e-3,
              n_balls = 9, ball_diameter = 8.0e-3, pitch_diameter = 36e-3},
  -- the reference paper's gear-shaft bearings (Table 3)
  ["6207"] = {bore = 35e-3, outer_diameter = 72e-3, width = 17e-3,
              n_balls = 9, ball_diameter = 9.2e-3, pitch_diameter = 53.5e-3},
  -- the bearing of the most used public bearing-fault test rigs
  ["6205"] = {bore = 25e-3, outer_diameter = 52e-3, width = 15e-3,
              n_balls = 9, ball_diameter = 7.94e-3, pitch_diameter = 39.04e-3},
  -- the test bearing of the MFPT bearing-fault rig (its published geometry: 8 balls of 0.235 in
  -- on a 1.245 in pitch circle, contact angle 0; the envelope is not published)
  MFPT = {n_balls = 8, ball_diameter = 0.235 * 25.4e-3, pitch_diameter = 1.245 * 25.4e-3,
          contact_angle = 0},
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

-- Cylindrical roller bearings (roller_bearing{}), kind = "roller".  Envelope (bore, outer
-- diameter, width) and the inner raceway diameter F from the public catalogues of the common
-- single-row NU designs; the internal geometry (roller count, diameter, effective length) is not
-- published and is estimated so that the ISO 281 dynamic load rating of the rollers matches the
-- catalogue's rating within 1 %; see docs/elements/roller_bearing.md.  pitch = F + roller diameter.
-- NU304, NU205 and NU207 have the envelopes of the 6304, 6205 and 6207 ball bearings: the
-- reference gearbox's and the rig's roller variants (bearings.as).
local rollers = {
  NU205  = {bore = 25e-3, outer_diameter = 52e-3, width = 15e-3, raceway_inner = 31.5e-3,
            n_rollers = 13, roller_diameter = 7.5e-3, roller_length = 7.7e-3, pitch_diameter = 39.0e-3},
  NU206  = {bore = 30e-3, outer_diameter = 62e-3, width = 16e-3, raceway_inner = 37.5e-3,
            n_rollers = 13, roller_diameter = 9.0e-3, roller_length = 10.5e-3, pitch_diameter = 46.5e-3},
  NU2206 = {bore = 30e-3, outer_diameter = 62e-3, width = 20e-3, raceway_inner = 37.5e-3,
            n_rollers = 13, roller_diameter = 9.0e-3, roller_length = 14.0e-3, pitch_diameter = 46.5e-3},
  NU304  = {bore = 20e-3, outer_diameter = 52e-3, width = 15e-3, raceway_inner = 27.5e-3,
            n_rollers = 11, roller_diameter = 9.0e-3, roller_length = 9.5e-3, pitch_diameter = 36.5e-3},
  NU207  = {bore = 35e-3, outer_diameter = 72e-3, width = 17e-3, raceway_inner = 44.0e-3,
            n_rollers = 14, roller_diameter = 10.0e-3, roller_length = 11.5e-3, pitch_diameter = 54.0e-3},
}
for name, p in pairs(rollers) do
  p.kind = "roller"
  presets[name] = p
end
for _, k in ipairs{"n_rollers", "roller_diameter", "roller_length"} do element_keys[k] = true end

-- Catalogue-true ball sets beside the paper's: the ball count and diameter of the common 6207 and
-- 6304 (9 balls of 7/16 in, 7 balls of 3/8 in) on the paper's pitch circles.  Their ISO 281 basic
-- dynamic ratings, 25.7 and 15.9 kN, are the catalogues' (tests/test_metadata.c); the paper's sets
-- rate 18.2 and 14.2 kN, 28 % and 11 % low, so they are not the catalogue bearings.
presets["6207-cat"] = {bore = 35e-3, outer_diameter = 72e-3, width = 17e-3,
                       n_balls = 9, ball_diameter = 11.1125e-3, pitch_diameter = 53.5e-3}
presets["6304-cat"] = {bore = 20e-3, outer_diameter = 52e-3, width = 15e-3,
                       n_balls = 7, ball_diameter = 9.525e-3, pitch_diameter = 36e-3}

-- Where each preset's rolling-element set comes from (shown by `hertz params` and the docs).
local sources = {
  ["6205"] = "the public drive-end test rig's published geometry (catalogue-true)",
  ["6207"] = "Zeng et al. 2025, Tables 2-3: the reference paper's ball sets, not the catalogue's",
  ["6304"] = "Zeng et al. 2025, Tables 2-3: the reference paper's ball sets, not the catalogue's",
  ["6207-cat"] = "the catalogue's ball set (its ISO 281 rating is the catalogue's)",
  ["6304-cat"] = "the catalogue's ball set (its ISO 281 rating is the catalogue's)",
  MFPT = "the MFPT bearing-fault rig's published test bearing (8 balls of 0.235 in on 1.245 in)",
}
for name in pairs(rollers) do
  sources[name] = "estimate: the catalogue envelope and rating, the roller set fitted to the "
                  .. "rating (+-8 % in frequency)"
end
for name, text in pairs(sources) do
  if presets[name] and not presets[name].source then presets[name].source = text end
end

-- Where the preset's set comes from: its `source` (bearings.define may give one).
function M.source(name)
  return M.get(name).source or "defined by the model (bearings.define), no source given"
end

-- One line for a model's `bearing` parameter: every preset with its source, the presets of one
-- source together ("6207, 6304: Zeng et al. ...").
function M.describe(names)
  local order, by = {}, {}
  for _, n in ipairs(names or M.names()) do
    local s = M.source(n)
    if not by[s] then by[s] = {}; order[#order + 1] = s end
    by[s][#by[s] + 1] = n
  end
  local parts = {}
  for _, s in ipairs(order) do parts[#parts + 1] = table.concat(by[s], ", ") .. ": " .. s end
  return table.concat(parts, "; ")
end

-- "ball" or "roller": which element a preset is for
function M.kind(name)
  return M.get(name).kind or "ball"
end

-- The preset of `kind` with the envelope (bore, outer diameter, width) of preset `name`: the
-- name itself when it already is of that kind.  So a model switches bearing type with
--   local construct = kind == "roller" and roller_bearing or ball_bearing
--   construct(bearings.with(bearings.as(preset, kind), {...}))
-- bearings.counterpart(name, kind): the same, or nil when there is none.  Among several of the
-- same envelope the first in name order wins ("6207" before "6207-cat").
function M.counterpart(name, kind)
  local p = M.get(name)
  if (p.kind or "ball") == kind then return name end
  for _, other in ipairs(M.names()) do
    local q = presets[other]
    if (q.kind or "ball") == kind and q.bore == p.bore and q.outer_diameter == p.outer_diameter
       and q.width == p.width then
      return other
    end
  end
  return nil
end

function M.as(name, kind)
  local p = M.get(name)
  local found = M.counterpart(name, kind)
  if found then return found end
  error(string.format("no %s bearing preset has the envelope of %s (%g x %g x %g mm)", kind, name,
                      p.bore * 1e3, p.outer_diameter * 1e3, p.width * 1e3), 2)
end

return M
