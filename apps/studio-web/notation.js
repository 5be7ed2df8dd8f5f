// The notation panel (docs/studio.md, "Notation"): the live HamNoSys, SiGML
// and ASL-LEX notation of the hand on screen. It is computed in the page by
// the project's C++ notate() compiled to WebAssembly (hs_notate in
// wasm/handshape_wasm.cpp), the same code as `handshape notate` and the
// lexicon's stored notation; never re-implemented here.
//
// The glyphs are written in the HamNoSysUnicode font (CTAN `hamnosys`, LPPL)
// when the studio can serve it (/api/notation/font: Debian's
// texlive-fonts-extra installs it); otherwise the panel shows the SiGML
// names alone.
import createHandshapeModel from '/wasm/handshape_model.js';

const FONT_FAMILY = 'HamNoSysUnicode';

let modulePromise = null;
let module = null;
let input = 0;
let pending = null;  // the latest values asked for before the module loaded
let fontState = 'none';  // 'none' | 'loading' | 'ready' | 'absent'


function loadModule() {
  modulePromise ??= createHandshapeModel().then(M => {
    module = M;
    input = M._malloc(8 * M._hs_control_count());
    if (pending) render(pending);
    return M;
  });
  return modulePromise;
}

// Once: /api/health says whether the studio has the font (public, so a
// missing font or a page not yet signed in is never a failed request).
function loadFont() {
  if (fontState !== 'none') return;
  if (typeof FontFace === 'undefined') { fontState = 'absent'; return; }
  fontState = 'loading';
  fetch('/api/health').then(r => r.json()).then(health => {
    if (!health.hamnosys_font) throw new Error('no HamNoSys font');
    return new FontFace(FONT_FAMILY, 'url(/api/notation/font)').load();
  }).then(f => {
    document.fonts.add(f);
    fontState = 'ready';
    const panel = document.getElementById('notation-panel');
    if (panel) panel.dataset.font = 'ready';
    const glyphs = document.getElementById('notation-glyphs');
    if (glyphs) glyphs.hidden = false;
  }, () => { fontState = 'absent'; });
}

/// The notation of 16 control values (degrees, Control order), as
/// handshape-notation/1 JSON (docs/file_formats.md); null until the
/// WebAssembly module has loaded.
export function notate(values) {
  if (!module) return null;
  module.HEAPF64.set(values, input / 8);
  return JSON.parse(module.UTF8ToString(module._hs_notate(input)));
}

function text(id, value) {
  const el = document.getElementById(id);
  if (el) el.textContent = value;
}

function render(values) {
  const n = notate(values);
  if (!n) return;
  pending = null;
  const panel = document.getElementById('notation-panel');
  if (!panel) return;
  const names = n.hamnosys.symbols.join(' ');
  // For tests and for copying: the SiGML names and the HamNoSys text.
  panel.dataset.sigml = names;
  panel.dataset.hamnosys = n.hamnosys.unicode;
  panel.dataset.font = fontState === 'ready' ? 'ready' : 'names';
  const glyphs = document.getElementById('notation-glyphs');
  if (glyphs) {
    glyphs.textContent = n.hamnosys.unicode;
    glyphs.hidden = fontState !== 'ready';
  }
  text('notation-names', names);
  const hc = n.sigml.handconfig;
  text('notation-handconfig',
       'handconfig ' + Object.entries(hc).map(([k, v]) => `${k}=${v}`).join(' '));
  const a = n.phonology.asl_lex;
  text('notation-features',
       `ASL-LEX: selected ${a.selected_fingers}, flexion ${a.flexion}, ` +
       `spread ${a.spread ? 'yes' : 'no'}, thumb ${a.thumb_position}` +
       (a.thumb_contact ? ', thumb contact' : ''));
}

/// The one call main.js makes whenever the pose changes: shows the notation
/// of these values (after the module has loaded, if it has not yet).
export function showNotation(values) {
  pending = Array.from(values);
  loadFont();
  if (module) render(pending);
  else loadModule();
}
