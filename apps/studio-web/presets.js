// The studio's one-click moves and starting hand (docs/studio.md, "Presets",
// "Fewer steps"), shared by the page (main.js) and the step count
// (scripts/studio_steps.mjs). No DOM here: Node imports it too.
//
// A preset's values are not written here: each is taken from a library entry
// (data/handshapes/*.json, served by /api/library), so that the library stays
// the one source of what a straight, curved or closed finger is.

/// Which library entry each preset copies. A finger preset sets the finger's
/// Fold and Curl the tip (bend, hook) to those of the entry's index finger and
/// leaves Sideways (spread) as it is; a thumb preset sets all four thumb
/// controls to the entry's.
export const PRESET_SOURCES = {
  finger: { straight: 'b', curved: 'c', closed: 'a' },
  thumb: { across: 'b', beside: 'open_b', out: '5' },
};
export const FINGER_PRESET_CONTROLS = ['bend', 'hook'];
export const THUMB_PRESET_CONTROLS = ['spread', 'bend', 'mcp', 'ip'];

/// The library handshape the page starts on and Reset returns to.
export const START_SHAPE = 'open_b';

/// "Spread all": the fingers fanned out from the middle finger, degrees
/// (+ toward the pinky side, docs/model.md, "Controls and correlations"),
/// within every range. Pressed again, every spread goes back to 0.
export const FAN = { index: -20, middle: 0, ring: 15, pinky: 25 };

/// Two values of a control closer than this are the same (degrees): the
/// sliders' step, and half the tenth the number fields show.
export const SAME_DEG = 0.5;

/// The presets' values from the library's entries ({id, handshape} objects,
/// as /api/library lists them): {finger: {straight: {bend, hook}, ...},
/// thumb: {across: {spread, bend, mcp, ip}, ...}}. A preset whose entry is
/// missing is left out.
export function presetsFrom(entries) {
  const byId = new Map(entries.map(e => [e.id, e.handshape]));
  const pick = (h, digit, keys) => Object.fromEntries(keys.map(k => [k, h[digit][k]]));
  const out = { finger: {}, thumb: {} };
  for (const [name, id] of Object.entries(PRESET_SOURCES.finger))
    if (byId.get(id)?.index) out.finger[name] = pick(byId.get(id), 'index', FINGER_PRESET_CONTROLS);
  for (const [name, id] of Object.entries(PRESET_SOURCES.thumb))
    if (byId.get(id)?.thumb) out.thumb[name] = pick(byId.get(id), 'thumb', THUMB_PRESET_CONTROLS);
  return out;
}
