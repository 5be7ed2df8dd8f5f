// The transcription studio page (docs/studio.md): shape a hand with the
// paper's 16 controls (§4), see it at once, start from a library handshape,
// save it to the lexicon, find it again, and restore older revisions.
import { api, setCsrfToken } from '/api.js';
import { loadModel } from '/model.js';
import { showNotation } from '/notation.js';
import { FAN, PRESET_SOURCES, SAME_DEG, START_SHAPE, presetsFrom } from '/presets.js';
import { HandView } from '/view.js';

const $ = id => document.getElementById(id);
// Each control in a signer's words (docs/studio.md, "Controls"): a label, a
// short explanation shown on hover and on focus, and the name the model and
// docs/model.md use ("Controls and correlations"), kept as a small second label.
// Directions follow docs/model.md: finger spread + is toward the little
// finger; bend 0-90 is the knuckle (MCP), 90-210 the middle joint (PIP).
const FINGER_CONTROLS = [
  ['spread', 'Sideways', 'Turns the finger sideways at the knuckle. + toward the little finger, − toward the thumb; 0 is straight along the palm.'],
  ['bend', 'Fold', 'Folds the finger into the palm. 0–90°: the knuckle folds with the finger straight (90° points it at the palm); past 90°, to 210°, the middle joint curls in too, into a fist. − bends it back.'],
  ['hook', 'Curl the tip', 'Curls the two outer joints (middle joint and tip) with the knuckle left as it is: a hook or claw. 0 straight, + curls.'],
];
const DIGITS = [
  { key: 'thumb', label: 'Thumb', controls: [
    ['spread', 'Away from the hand', 'Moves the thumb away from the side of the hand. 10° lies against the index; + opens it out to 90°, and from about 58° it also turns its pad toward the fingers.'],
    ['bend', 'Across the palm', 'Swings the thumb in front of the palm toward the little finger. 0 beside the index, 90° in front of the palm, 120° reaches the little finger; − behind the palm.'],
    ['mcp', 'Knuckle', 'Bends the thumb at its knuckle, the joint below the tip joint. + bends it toward the palm, − bends it back.'],
    ['ip', 'Tip joint', 'Bends the tip of the thumb. + bends it toward the palm, − bends it back.']] },
  { key: 'index', label: 'Index', controls: FINGER_CONTROLS },
  { key: 'middle', label: 'Middle', controls: FINGER_CONTROLS },
  { key: 'ring', label: 'Ring', controls: FINGER_CONTROLS },
  { key: 'pinky', label: 'Pinky', controls: FINGER_CONTROLS },
];
// The model's name of each control (docs/model.md), shown beside the words.
const MODEL_NAMES = { spread: 'Spread', bend: 'Bend', hook: 'Hook', mcp: 'MCP', ip: 'IP' };
// The wrist and forearm (docs/studio.md, "Wrist and forearm";
// docs/conventions.md, "Orientation" and "Wrist and forearm"): where the
// fingers point and the palm faces in the signer's space, and the wrist's
// three angles, in the model's order (hs_orient). + directions as the model's.
const WRIST_CONTROLS = [
  ['flexion', 'Bend wrist', 'Flexion', 'Bends the hand at the wrist toward the palm (+, palm flexion) or back toward the back of the hand (−, extension). The hand keeps pointing where the pickers say; the forearm swings behind it. 80° forward to 70° back.'],
  ['deviation', 'Tilt sideways', 'Deviation', 'Tilts the hand at the wrist toward the thumb (+, radial) or toward the little finger (−, ulnar), in the plane of the palm. 20° toward the thumb to 30° toward the little finger.'],
  ['forearm_rotation', 'Turn forearm', 'Pronation', 'Turns the forearm about its own length: + turns the palm down (pronation), − turns it up (supination), 80° either way; the forearm shows the turn behind the hand.'],
];
// The named directions of the two pickers, in the signer's space (+X the
// signer's left, +Y up, +Z forward), in the signer's words.
const DIRECTIONS = [
  ['up', 'up', [0, 1, 0]], ['down', 'down', [0, -1, 0]],
  ['forward', 'forward, toward the watcher', [0, 0, 1]], ['back', 'back, toward you', [0, 0, -1]],
  ['left', 'to your left', [1, 0, 0]], ['right', 'to your right', [-1, 0, 0]],
];
// The citation form (fingers up, palm forward, straight wrist): what a
// handshape without an orientation means (HandOrientation::isCitation).
const CITATION = [0, 1, 0, 0, 0, 1, 0, 0, 0];
const isCitation = o => o.every((v, i) => v === CITATION[i]);
// Directions closer than this to parallel (cos 30°) are not an orientation
// (makeOrientation's bound).
const PARALLEL_COS = Math.cos(30 * Math.PI / 180);
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
// `v` turned by the smallest rotation that takes unit `from` to unit `to`
// (Rodrigues); opposite directions turn about `axis`. The pickers use it to
// turn the other direction with the hand when a pick would make the two
// parallel (fingers up → forward with the palm forward: the palm turns down).
function turnWith(from, to, v, axis) {
  const c = dot(from, to);
  let k = [from[1] * to[2] - from[2] * to[1], from[2] * to[0] - from[0] * to[2], from[0] * to[1] - from[1] * to[0]];
  let sn = Math.hypot(...k);
  if (sn < 1e-9) {
    if (c > 0) return v.slice();
    k = axis; sn = 0;  // 180° about the axis
  } else k = k.map(x => x / sn);
  const kv = [k[1] * v[2] - k[2] * v[1], k[2] * v[0] - k[0] * v[2], k[0] * v[1] - k[1] * v[0]], kd = dot(k, v);
  return v.map((x, i) => x * c + kv[i] * sn + k[i] * kd * (1 - c));
}
// Where a finger's Bend moves from the knuckle to the middle joint, degrees
// (docs/model.md: MCP = clamp(bend, −15, 90), PIP = bend − 90).
const BEND_PHASE = 90;

function setStatus(text, error = false) {
  const s = $('status');
  s.textContent = text;
  s.classList.toggle('error', error);
}

function fmt(v) { return (Math.round(v * 10) / 10).toString(); }

class Studio {
  constructor(model, view) {
    this.model = model;
    this.view = view;
    this.controls = model.info.controls;  // [{name, min, max, neutral}]
    this.index = Object.fromEntries(this.controls.map((c, i) => [c.name, i]));
    this.values = this.controls.map(c => c.neutral);
    // Where the page starts and Reset goes: open B once the library is in
    // (START_SHAPE), the neutral controls until then or without a library.
    this.startValues = this.values.slice();
    this.startName = 'the neutral hand';
    this.left = false;
    this.orientation = CITATION.slice();  // 9 numbers, hs_orient's order
    this.wrist = model.info.wrist;  // [{name, min, max, neutral}]
    this.undoStack = [];
    this.redoStack = [];
    this.openSign = null;  // {id, revision, gloss}
    this.compare = null;  // {name, values, posedLeft}: the hand drawn over this one (Compare)
    this.spelling = null;  // the Spell box's word: POST /api/spell's answer, frame, playing
    this.library = [];
    this.lastPose = null;
    this.feedbackTimer = 0;
    this.buildControls();
    this.buildWrist();
    this.bind();
    this.update();
  }

  // ---- controls ----
  buildControls() {
    const holder = $('controls');
    for (const d of DIGITS) {
      const fs = document.createElement('fieldset');
      fs.className = 'digit';
      fs.innerHTML = `<legend><span>${d.label}</span></legend>`;
      // One-click moves (presets.js): their values come with the library,
      // so the buttons wait for it (setPresets).
      const kind = d.key === 'thumb' ? 'thumb' : 'finger';
      const bar = document.createElement('div');
      bar.className = 'presets';
      bar.setAttribute('role', 'group');
      bar.setAttribute('aria-label', `${d.label} in one step`);
      for (const preset of Object.keys(PRESET_SOURCES[kind])) {
        const b = document.createElement('button');
        b.type = 'button';
        b.dataset.preset = `${d.key}.${preset}`;
        b.textContent = preset;
        b.disabled = true;
        b.onclick = () => {
          const values = this.presets[kind][preset];
          const next = this.values.slice();
          for (const [k, v] of Object.entries(values)) next[this.index[`${d.key}.${k}`]] = v;
          this.apply(next, `${d.label} ${preset}`);
        };
        bar.appendChild(b);
      }
      fs.querySelector('legend').appendChild(bar);
      for (const [key, label, explain] of d.controls) {
        const name = `${d.key}.${key}`, c = this.controls[this.index[name]];
        const row = document.createElement('div');
        row.className = 'control';
        row.dataset.control = name;
        const id = `ctl-${d.key}-${key}`, exp = `exp-${d.key}-${key}`;
        // A finger's Bend shows its two phases: a tick at 90° (the datalist)
        // and the joint each side of it moves.
        const phased = key === 'bend' && d.key !== 'thumb';
        const at = f => `calc(8px + (100% - 16px) * ${f})`;  // over the track, not the thumb's ends
        const frac = v => (v - c.min) / (c.max - c.min), mark = frac(BEND_PHASE), zero = frac(0);
        row.innerHTML =
          `<label for="${id}">${label} <span class="model-name">${MODEL_NAMES[key]}</span></label>` +
          `<div class="slider"><input type="range" id="${id}" min="${c.min}" max="${c.max}" step="0.5" ` +
          `aria-label="${d.label} ${label} (${MODEL_NAMES[key]})" aria-describedby="${exp}"` +
          `${phased ? ` list="ticks-${d.key}-${key}"` : ''}>` +
          (phased
            ? `<datalist id="ticks-${d.key}-${key}"><option value="0"></option><option value="${BEND_PHASE}"></option></datalist>` +
              `<div class="phases" aria-hidden="true">` +
              `<span class="phase knuckle" style="left:${at(zero)};width:calc((100% - 16px) * ${mark - zero})">knuckle</span>` +
              `<span class="phase-mark" style="left:${at(mark)}"><b>${BEND_PHASE}°</b></span>` +
              `<span class="phase middle" style="left:${at(mark)};right:8px">middle joint</span></div>`
            : '') +
          `</div>` +
          `<span><input type="number" step="0.5" id="num-${d.key}-${key}" aria-label="${d.label} ${label}, degrees" aria-describedby="${exp}">°</span>` +
          `<div class="explain" id="${exp}" role="tooltip">${pictureOf(d.key, key)}<span>${explain}</span></div>`;
        fs.appendChild(row);
        const range = row.querySelector('input[type=range]'), num = row.querySelector('input[type=number]');
        range.addEventListener('pointerdown', () => this.beginEdit());
        // Ctrl+Z on a focused slider is an undo, not a slider move: a snapshot
        // taken here would be what the undo pops, and nothing would change.
        range.addEventListener('keydown', e => { if (!(e.ctrlKey || e.metaKey)) this.beginEdit(); });
        range.addEventListener('input', e => this.setValue(name, Number(range.value), e.timeStamp));
        range.addEventListener('change', () => this.endEdit());
        num.addEventListener('change', () => {
          const v = Number(num.value);
          if (num.value === '' || !Number.isFinite(v)) { this.syncInputs(); return; }
          this.beginEdit();
          this.setValue(name, v);
          this.endEdit();
        });
      }
      holder.appendChild(fs);
    }
  }

  // The "Wrist & forearm" group (docs/studio.md): the two direction pickers
  // and the wrist's three sliders, built like the digits' controls (label,
  // model name, slider over the range, number field beyond it, explanation
  // on hover and focus, one undo step per edit).
  buildWrist() {
    const fs = document.createElement('fieldset');
    fs.className = 'digit wrist';
    fs.id = 'wrist-controls';
    fs.innerHTML = '<legend><span>Wrist &amp; forearm</span></legend>';
    const picks = [
      ['fingers', 'Fingers point', 'Where the fingers point, from you, the signer: up (as in B), down (as in P and Q), forward toward the person watching, back toward you, or to your left or right (H points them across the body).'],
      ['palm', 'Palm faces', 'Where the palm faces: forward toward the person watching (as in B), back toward you, up, down, or to your left or right. A palm cannot face where the fingers point: picking that turns the other direction with the hand.'],
    ];
    for (const [key, label, explain] of picks) {
      const row = document.createElement('div');
      row.className = 'control pick';
      row.dataset.control = `orientation.${key}`;
      const id = `ori-${key}`, exp = `exp-ori-${key}`;
      row.innerHTML = `<label for="${id}">${label} <span class="model-name">${key === 'fingers' ? 'Fingers' : 'Palm'}</span></label>` +
        `<select id="${id}" aria-describedby="${exp}">` +
        DIRECTIONS.map(([v, words]) => `<option value="${v}">${words}</option>`).join('') +
        `<option value="other" disabled hidden>other</option></select>` +
        `<div class="explain" id="${exp}" role="tooltip"><span>${explain}</span></div>`;
      fs.appendChild(row);
      const select = row.querySelector('select');
      select.addEventListener('change', () => this.pickDirection(key, select.value));
    }
    this.wrist.forEach((w, i) => {
      const [key, label, modelName, explain] = WRIST_CONTROLS[i];
      const row = document.createElement('div');
      row.className = 'control';
      row.dataset.control = `wrist.${key}`;
      const id = `ctl-wrist-${key}`, exp = `exp-wrist-${key}`;
      row.innerHTML =
        `<label for="${id}">${label} <span class="model-name">${modelName}</span></label>` +
        `<div class="slider"><input type="range" id="${id}" min="${w.min}" max="${w.max}" step="0.5" ` +
        `aria-label="Wrist ${label} (${modelName})" aria-describedby="${exp}"></div>` +
        `<span><input type="number" step="0.5" id="num-wrist-${key}" aria-label="Wrist ${label}, degrees" aria-describedby="${exp}">°</span>` +
        `<div class="explain" id="${exp}" role="tooltip">${wristPicture(key)}<span>${explain}</span></div>`;
      fs.appendChild(row);
      const range = row.querySelector('input[type=range]'), num = row.querySelector('input[type=number]');
      const set = v => { const o = this.orientation.slice(); o[6 + i] = v; this.orientation = o; this.update(); };
      range.addEventListener('pointerdown', () => this.beginEdit());
      range.addEventListener('keydown', e => { if (!(e.ctrlKey || e.metaKey)) this.beginEdit(); });
      range.addEventListener('input', () => set(Number(range.value)));
      range.addEventListener('change', () => this.endEdit());
      num.addEventListener('change', () => {
        const v = Number(num.value);
        if (num.value === '' || !Number.isFinite(v)) { this.syncWrist(); return; }
        this.beginEdit();
        set(v);
        this.endEdit();
      });
    });
    const straight = document.createElement('button');
    straight.type = 'button';
    straight.id = 'wrist-citation';
    straight.textContent = 'Fingers up, palm forward';
    straight.title = 'The citation orientation: fingers up, palm forward, the wrist straight (what a handshape without an orientation means)';
    straight.onclick = () => this.applyOrientation(CITATION, 'Fingers up, palm forward, wrist straight');
    fs.querySelector('legend').appendChild(straight);
    $('controls').appendChild(fs);
  }
  // A picker's choice: that direction, the other one kept unless the two
  // would be (nearly) parallel, then turned with the hand (turnWith).
  pickDirection(key, value) {
    const d = DIRECTIONS.find(x => x[0] === value);
    if (!d) return;
    const o = this.orientation, fingers = o.slice(0, 3), palm = o.slice(3, 6);
    const norm = v => { const n = Math.hypot(...v); return v.map(x => x / n); };
    let f = norm(fingers), p = norm(palm);
    if (key === 'fingers') {
      const next = d[2];
      if (Math.abs(dot(next, p)) > PARALLEL_COS) p = turnWith(f, next, p, p);
      f = next;
    } else {
      const next = d[2];
      if (Math.abs(dot(next, f)) > PARALLEL_COS) f = turnWith(p, next, f, f);
      p = next;
    }
    const round = v => v.map(x => (Math.abs(x) < 1e-12 ? 0 : Math.round(x * 1e12) / 1e12));
    this.applyOrientation([...round(f), ...round(p), ...o.slice(6)],
      `${key === 'fingers' ? 'Fingers point' : 'Palm faces'} ${d[1]}`);
  }
  applyOrientation(orientation, message) {
    if (this.model.orient(orientation, this.left).error) { this.syncWrist(); return; }
    this.snapshot();
    this.orientation = orientation.slice();
    this.update();
    if (message) setStatus(message);
  }
  // The wrist group's inputs from the state, the clamped ones outlined.
  syncWrist(clamps = this.lastPlacement ? this.lastPlacement.clamps : []) {
    const clamped = new Set(clamps.map(c => c.name));
    this.wrist.forEach((w, i) => {
      const key = WRIST_CONTROLS[i][0], v = this.orientation[6 + i];
      const range = $(`ctl-wrist-${key}`), num = $(`num-wrist-${key}`);
      range.value = String(v);
      range.setAttribute('aria-valuetext', `${fmt(v)} degrees`);
      if (document.activeElement !== num) num.value = fmt(v);
      range.closest('.control').classList.toggle('clamped', clamped.has(w.name));
    });
    const block = this.model.orientationToJson(this.orientation);
    for (const key of ['fingers', 'palm']) {
      const select = $(`ori-${key}`), name = block && block[key];
      const named = typeof name === 'string' && DIRECTIONS.some(d => d[0] === name);
      const other = select.querySelector('option[value=other]');
      other.hidden = named;
      other.textContent = named ? 'other' : `other (${typeof name === 'string' ? name : 'as saved'})`;
      select.value = named ? name : 'other';
    }
  }

  bind() {
    $('undo').onclick = () => this.undo();
    $('redo').onclick = () => this.redo();
    $('reset').onclick = () => this.apply(this.startValues, `Reset to ${this.startName}`);
    $('spread-all').onclick = () => {
      const fanned = Object.entries(FAN).every(([f, v]) => this.values[this.index[`${f}.spread`]] === v);
      const next = this.values.slice();
      for (const [f, v] of Object.entries(FAN)) next[this.index[`${f}.spread`]] = fanned ? 0 : v;
      this.apply(next, fanned ? 'Fingers together' : 'Fingers spread');
    };
    for (const r of document.querySelectorAll('input[name=hand]'))
      r.addEventListener('change', () => {
        this.snapshot();
        const left = r.value === 'left' && r.checked;
        // The other hand's orientation is the mirror image (mirroredOrientation,
        // as the CLI's --hand): a right H points left, a left H right.
        if (left !== this.left) this.orientation = this.model.mirrorOrientation(this.orientation);
        this.left = left;
        this.update();
      });
    for (const b of document.querySelectorAll('[data-view]')) b.onclick = () => this.view.setView(b.dataset.view, this.model.pose(this.values, this.left).landmarks);
    document.addEventListener('keydown', e => {
      if (!(e.ctrlKey || e.metaKey) || e.key.toLowerCase() !== 'z') return;
      if (e.target.matches('input[type=text], input:not([type]), textarea, input[type=search]')) return;
      e.preventDefault();
      e.shiftKey ? this.redo() : this.undo();
    });
    $('library-search').addEventListener('input', () => this.renderLibrary());
    $('save-form').addEventListener('submit', e => { e.preventDefault(); this.save(false); });
    $('save-new').onclick = () => this.save(true);
    $('new-sign').onclick = () => {
      $('gloss').value = '';
      $('notes').value = '';
      this.setOpen(null);
      $('history').innerHTML = '';
      setStatus('A new sign: the next save creates it');
      $('gloss').focus();
    };
    let searchTimer = 0;
    $('sign-search').addEventListener('input', () => {
      clearTimeout(searchTimer);
      this.lastSearch = 'gloss';
      searchTimer = setTimeout(() => this.searchGloss(), 150);
    });
    $('find-by-shape').onclick = () => { this.lastSearch = 'shape'; this.searchShape(); };
    $('include-library').addEventListener('change', () => (this.lastSearch === 'shape' ? this.searchShape() : this.searchGloss()));
    $('import-file').addEventListener('change', () => this.importFile());
    $('compare-with').addEventListener('change', () => {
      const e = this.library.find(x => x.id === $('compare-with').value);
      if (e) this.startCompare(e.display, e.handshape);
      else this.stopCompare();
    });
    $('compare-stop').onclick = () => this.stopCompare();
    $('spell-form').addEventListener('submit', e => { e.preventDefault(); this.playSpelling(); });
    $('spell-scrub').addEventListener('input', () => {
      if (!this.spelling) return;
      this.pauseSpelling();
      this.showSpellFrame(Number($('spell-scrub').value));
    });
    $('spell-edit').onclick = () => this.editSpellFrame();
    $('transcriber').value = localStorage.getItem('handshape.transcriber') || '';
    $('transcriber').addEventListener('change', () => localStorage.setItem('handshape.transcriber', $('transcriber').value));
  }

  // Signed in (accounts): the transcriber is the user, not a free field.
  setUser(user) {
    this.user = user;
    if (!user) return;
    $('transcriber').value = user.name;
    $('transcriber').readOnly = true;
    $('transcriber').title = 'With accounts, what you save is recorded as yours';
    $('review-comment-label').hidden = !(user.role === 'reviewer' || user.role === 'admin');
  }

  // ---- state, undo/redo ----
  state() { return { values: this.values.slice(), left: this.left, orientation: this.orientation.slice() }; }
  snapshot() {
    this.undoStack.push(this.state());
    if (this.undoStack.length > 500) this.undoStack.shift();
    this.redoStack = [];
  }
  beginEdit() { if (!this.editing) { this.editing = true; this.snapshot(); } }
  endEdit() { this.editing = false; this.updateButtons(); }
  restoreState(s) {
    this.values = s.values.slice();
    this.left = s.left;
    this.orientation = s.orientation.slice();
    document.querySelector(`input[name=hand][value=${s.left ? 'left' : 'right'}]`).checked = true;
    this.update();
  }
  undo() {
    if (!this.undoStack.length) return;
    this.redoStack.push(this.state());
    this.restoreState(this.undoStack.pop());
  }
  redo() {
    if (!this.redoStack.length) return;
    this.undoStack.push(this.state());
    this.restoreState(this.redoStack.pop());
  }
  apply(values, message, orientation) {
    this.snapshot();
    this.values = values.slice();
    if (orientation) this.orientation = orientation.slice();
    this.update();
    if (message) setStatus(message);
  }
  setValue(name, v, inputTime) {
    this.values[this.index[name]] = v;
    this.inputTime = inputTime;
    this.update();
  }
  updateButtons() {
    $('undo').disabled = !this.undoStack.length;
    $('redo').disabled = !this.redoStack.length;
  }

  // Poses with the wasm model and updates everything that follows at once.
  // The editor's hand replaces a spelled frame on screen.
  update() {
    if (this.spelling) this.pauseSpelling();
    const pose = this.model.pose(this.values, this.left);
    this.lastPose = pose;
    this.view.setPose(pose.bodies, this.left);
    const placement = this.model.orient(this.orientation, this.left);
    this.lastPlacement = placement.error ? null : placement;
    if (!placement.error) this.view.setOrientation(placement);
    this.syncInputs(pose.clamps);
    this.syncWrist();
    this.renderClamps(pose.clamps);
    showNotation(this.values);  // the notation panel (notation.js)
    this.renderCompare();  // after: it poses the compared hand into the same buffers
    this.updateButtons();
    clearTimeout(this.feedbackTimer);
    this.feedbackTimer = setTimeout(() => this.fetchFeedback(), 120);
  }

  syncInputs(clamps = this.lastPose ? this.lastPose.clamps : []) {
    const clamped = new Set(clamps.map(c => c.control));
    for (const c of this.controls) {
      const [d, k] = c.name.split('.');
      const v = this.values[this.index[c.name]];
      const range = $(`ctl-${d}-${k}`), num = $(`num-${d}-${k}`);
      range.value = String(v);
      range.setAttribute('aria-valuetext', `${fmt(v)} degrees`);
      if (document.activeElement !== num) num.value = fmt(v);
      range.closest('.control').classList.toggle('clamped', clamped.has(c.name));
    }
  }

  handshape() {
    const h = { format: 'handshape/1', hand: this.left ? 'left' : 'right' };
    this.controls.forEach((c, i) => {
      const [d, k] = c.name.split('.');
      (h[d] ??= {})[k] = this.values[i];
    });
    // The orientation block only when it is not the citation form, which is
    // what a handshape without one means (docs/file_formats.md).
    if (!isCitation(this.orientation)) {
      const block = this.model.orientationToJson(this.orientation);
      if (block) h.orientation = block;
    }
    return h;
  }
  // A handshape/1 object's orientation as the 9 numbers (the citation form
  // without one); an unreadable one says so and reads as the citation form.
  orientationOf(h) {
    if (!h || !h.orientation) return CITATION.slice();
    try {
      return this.model.orientationFromJson(h.orientation);
    } catch (e) {
      setStatus(`The orientation could not be read (${e.message}); showing fingers up, palm forward`, true);
      return CITATION.slice();
    }
  }
  valuesOf(h) {
    return this.controls.map(c => {
      const [d, k] = c.name.split('.');
      return h[d] && typeof h[d][k] === 'number' ? h[d][k] : c.neutral;
    });
  }
  loadHandshape(h, orientation = this.orientationOf(h)) {
    const values = this.valuesOf(h);
    this.snapshot();
    this.values = values;
    this.orientation = orientation.slice();
    this.left = h.hand === 'left';
    document.querySelector(`input[name=hand][value=${this.left ? 'left' : 'right'}]`).checked = true;
    this.update();
    this.view.frame(this.model.pose(this.values, this.left).landmarks);
  }

  // ---- feedback ----
  renderClamps(clamps) {
    // The wrist's clamps (hs_orient) after the controls', by their labels.
    const wrist = (this.lastPlacement ? this.lastPlacement.clamps : []).map(c => {
      const w = WRIST_CONTROLS.find(x => x[0] === c.name);
      return { control: `wrist ${w ? w[1].toLowerCase() : c.name} (${c.name.replace('_', ' ')})`, asked: c.asked, used: c.used };
    });
    const all = clamps.concat(wrist);
    $('clamps').innerHTML = all.length
      ? `<span class="warn">Clamped: ${all.map(c => `${c.control} ${fmt(c.asked)}° → ${fmt(c.used)}°`).join(', ')}</span>`
      : '<span class="ok">Every control within its range</span>';
  }
  async fetchFeedback() {
    try {
      const r = await api.pose(this.handshape());
      const near = r.nearest_library || [];
      $('nearest').innerHTML = near.length
        ? 'Nearest library handshape: ' + near.map((n, i) =>
            `${i ? '' : '<strong>'}${escapeHtml(signerName(n.name || n.id))} (${n.distance_mm.toFixed(1)} mm)${i ? '' : '</strong>'}`).join(', ')
        : 'Nearest library handshape: no library in this build';
      if (r.collisions === null || r.collisions === undefined) $('collisions').textContent = 'Collisions: not checked in this build';
      else if (!r.collisions.length) $('collisions').innerHTML = '<span class="ok">No fingers collide</span>';
      else $('collisions').innerHTML = '<span class="warn">Colliding: ' + r.collisions.map(c =>
        `${escapeHtml(c.a)} / ${escapeHtml(c.b)} ${Number(c.depth_mm).toFixed(1)} mm`).join(', ') + '</span>';
    } catch (e) {
      $('nearest').textContent = `Feedback unavailable: ${e.message}`;
    }
  }

  // The one-click moves' values, from the library's entries (presets.js).
  setPresets(entries) {
    this.presets = presetsFrom(entries);
    for (const b of document.querySelectorAll('[data-preset]')) {
      const [digit, preset] = b.dataset.preset.split('.');
      const kind = digit === 'thumb' ? 'thumb' : 'finger';
      const values = this.presets[kind][preset];
      const label = DIGITS.find(x => x.key === digit).label;
      b.disabled = !values;
      b.title = values
        ? `${label} ${preset}, as in ${signerName(PRESET_SOURCES[kind][preset])}: ` +
          Object.entries(values).map(([k, v]) => `${MODEL_NAMES[k]} ${v}°`).join(', ')
        : `${label} ${preset}: not in this build's library`;
    }
  }

  // ---- compare ----
  // The hand on screen beside another (docs/studio.md, "Compare"): a library
  // entry or a saved revision, drawn translucent over this one in the same
  // hand, with every control that differs listed and taken over in one click
  // (an edit like any other: Undo takes it back).
  startCompare(name, handshape) {
    this.compare = { name, values: this.valuesOf(handshape), posedLeft: null };
    this.renderCompare();
    setStatus(`Comparing with ${name}`);
  }
  stopCompare() {
    this.compare = null;
    $('compare-with').value = '';
    this.renderCompare();
  }
  renderCompare() {
    const list = $('compare-list'), summary = $('compare-summary');
    list.innerHTML = '';
    $('compare-stop').hidden = !this.compare;
    if (!this.compare) {
      summary.textContent = '';
      this.view.setGhost(null, this.left);
      return;
    }
    const { name, values } = this.compare;
    // The compared hand moves only when the hand (right/left) changes; the
    // list below follows every edit.
    if (this.compare.posedLeft !== this.left) {
      this.view.setGhost(this.model.pose(values, this.left).bodies, this.left);
      this.compare.posedLeft = this.left;
    }
    const differing = this.controls.map((c, i) => i).filter(i => Math.abs(this.values[i] - values[i]) >= SAME_DEG);
    summary.textContent = differing.length
      ? `${name} is drawn in blue over this hand; ${differing.length} control${differing.length > 1 ? 's differ' : ' differs'}:`
      : `Every control is as in ${name}.`;
    const take = (next, message) => this.apply(next, message);
    for (const i of differing) {
      const label = controlLabel(this.controls[i].name);
      const li = document.createElement('li');
      li.dataset.compare = this.controls[i].name;
      li.innerHTML = `<span>${escapeHtml(label)} <span class="meta">${fmt(this.values[i])}° here, ` +
        `${fmt(values[i])}° in ${escapeHtml(name)}</span></span>`;
      const b = document.createElement('button');
      b.type = 'button';
      b.textContent = 'Take';
      b.title = `Set ${label} to ${fmt(values[i])}°, as in ${name}`;
      b.onclick = () => { const next = this.values.slice(); next[i] = values[i]; take(next, `${label} as in ${name}`); };
      li.appendChild(b);
      list.appendChild(li);
    }
    if (differing.length > 1) {
      const li = document.createElement('li');
      const b = document.createElement('button');
      b.type = 'button';
      b.id = 'compare-take-all';
      b.textContent = `Take all from ${name}`;
      b.onclick = () => take(values, `Every control as in ${name}`);
      li.appendChild(b);
      list.appendChild(li);
    }
  }
  fillCompareChoices() {
    const select = $('compare-with');
    select.length = 1;  // keep the prompt
    for (const e of this.library.slice().sort((a, b) => a.group - b.group || a.key.localeCompare(b.key, 'en', { numeric: true }))) {
      const o = document.createElement('option');
      o.value = e.id;
      o.textContent = e.display;
      select.appendChild(o);
    }
  }

  // ---- spell ----
  // The Spell box (docs/studio.md, "Spell"): the server spells the text with
  // the CLI's planner (POST /api/spell, animation/fingerspelling.h) and sends
  // every frame's controls at its fps; the page poses each frame with its own
  // model, in the editor's hand, without changing the editor's controls until
  // Edit this frame takes one over.
  async playSpelling() {
    if (this.spelling?.playing) { this.pauseSpelling(); return; }
    const text = $('spell-text').value.trim();
    if (!text) { setStatus('Type a word to spell', true); $('spell-text').focus(); return; }
    const rate = Number($('spell-rate').value);
    const key = JSON.stringify([text, rate, this.left]);
    if (!this.spelling || this.spelling.key !== key) {
      let r;
      try {
        r = await api.spell(text, rate, this.left ? 'left' : 'right');
      } catch (e) { setStatus(`Cannot spell: ${e.message}`, true); return; }
      this.spelling = { key, text, ...r, frame: 0, playing: false };
      const scrub = $('spell-scrub');
      scrub.max = String(r.frames.length - 1);
      scrub.disabled = false;
      $('spell-edit').disabled = false;
      $('spell-letters').innerHTML = r.letters.map((l, i) => `<span data-letter="${i}">${escapeHtml(l.character)}</span>`).join('');
    }
    const s = this.spelling;
    if (s.frame >= s.frames.length - 1) s.frame = 0;
    s.playing = true;
    $('spell-play').textContent = 'Pause';
    setStatus(`Spelling ${s.text} at ${fmt(rate)} letters/s`);
    let first = s.frame, t0 = performance.now();
    const tick = now => {
      if (this.spelling !== s || !s.playing) return;
      let f = first + Math.floor(((now - t0) / 1000) * s.fps);
      if (f >= s.frames.length) {
        if (!$('spell-loop').checked) {
          this.showSpellFrame(s.frames.length - 1);
          this.pauseSpelling();
          return;
        }
        first = 0;
        t0 = now;
        f = 0;
      }
      this.showSpellFrame(f);
      requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  }
  pauseSpelling() {
    if (!this.spelling?.playing) return;
    this.spelling.playing = false;
    $('spell-play').textContent = 'Play';
  }
  // Frame f of the spelled word on screen, its letter marked: the letter held
  // or, between two holds, the one the hand is moving to.
  showSpellFrame(f) {
    const s = this.spelling;
    s.frame = Math.max(0, Math.min(f, s.frames.length - 1));
    $('spell-scrub').value = String(s.frame);
    this.view.setPose(this.model.pose(s.frames[s.frame], this.left).bodies, this.left);
    // The frame's orientation and the wrist's place (J and Z move, H, P, Q
    // turn: docs/animation.md), when the server sends them.
    if (s.orientations) {
      const placement = this.model.orient(s.orientations[s.frame], this.left);
      if (!placement.error) this.view.setOrientation(placement, s.positions[s.frame]);
    }
    const t = s.frame / s.fps;
    let now = s.letters.findIndex(l => t < l.hold_end);
    if (now < 0) now = s.letters.length - 1;
    s.letter = now;
    for (const span of document.querySelectorAll('#spell-letters span'))
      span.classList.toggle('now', Number(span.dataset.letter) === now);
  }
  editSpellFrame() {
    const s = this.spelling;
    if (!s) return;
    this.pauseSpelling();
    const { frame } = s, letter = s.letters[s.letter];
    this.apply(s.frames[frame], `Frame ${frame} of ${s.text} (${letter.character}) in the editor`,
               s.orientations ? s.orientations[frame] : null);
  }

  // ---- library ----
  async loadLibrary() {
    const neutral = { id: 'neutral', name: 'Neutral',
                      description: 'every control at its neutral value: fingers straight, the thumb against the index (it sinks into it)',
                      handshape: { format: 'handshape/1' }, thumbnail: null };
    try {
      const r = await api.library();
      this.library = [neutral, ...r.entries].map(signerEntry);
    } catch (e) {
      this.library = [signerEntry(neutral)];
      setStatus(`Library unavailable: ${e.message}`, true);
    }
    this.renderLibrary();
    this.fillCompareChoices();
    this.setPresets(this.library);
    // The first hand a signer sees is a valid one. The neutral controls put
    // the thumb at the bottom of its spread range, 10.7 mm inside the index
    // metacarpal, and the feedback would open on "Colliding"; open B (flat
    // hand, thumb alongside) is the flat hand the neutral stands for.
    const start = this.library.find(e => e.id === START_SHAPE);
    if (start) {
      this.startValues = this.valuesOf(start.handshape);
      this.startName = start.display;
      // Only if nothing was done while the library loaded.
      if (!this.undoStack.length && !this.openSign) {
        this.values = this.startValues.slice();
        this.update();
      }
    }
  }
  renderLibrary() {
    const q = $('library-search').value.trim().toLowerCase();
    const list = $('library-list');
    list.innerHTML = '';
    // Searching: the exact name (or id) first, then names that start with the
    // text, then names with a word that does; a description only answers a
    // query of 3 letters or more. Everything else is filtered out, so "T"
    // lists T alone, not every entry whose description has a "t".
    const rank = e => {
      const d = e.display.toLowerCase(), id = e.id.toLowerCase(), n = (e.name || '').toLowerCase();
      if (d === q || id === q || n === q) return 0;
      if (d.startsWith(q) || id.startsWith(q) || n.startsWith(q)) return 1;
      if (`${d} ${id} ${n}`.split(/[\s_]+/).some(w => w.startsWith(q))) return 2;
      if (q.length >= 3 && (e.description || '').toLowerCase().includes(q)) return 3;
      return -1;
    };
    const order = (a, b) => a.group - b.group || a.key.localeCompare(b.key, 'en', { numeric: true });
    const shown = this.library.map(e => [q ? rank(e) : 0, e]).filter(([r]) => r >= 0)
      .sort((a, b) => a[0] - b[0] || order(a[1], b[1])).map(([, e]) => e);
    let group = -1;
    for (const e of shown) {
      // Without a search the picker is grouped: letters, numbers, the others.
      if (!q && e.group !== group) {
        group = e.group;
        const h = document.createElement('li');
        h.className = 'group';
        h.setAttribute('role', 'presentation');
        h.textContent = LIBRARY_GROUPS[group];
        list.appendChild(h);
      }
      const li = document.createElement('li');
      const b = document.createElement('button');
      b.type = 'button';
      b.dataset.library = e.id;
      // The model's own name and id on hover, so docs and the CLI still match.
      const also = inventoryNames(e);
      b.title = `${e.display}${e.id !== e.display ? ` (${e.id})` : ''}${also ? ` — ${also}` : ''}` +
        `${e.description ? `\n${e.description}` : ''}`;
      if (e.thumbnail) {
        const img = document.createElement('img');
        img.src = e.thumbnail;
        img.alt = '';
        img.loading = 'lazy';
        b.appendChild(img);
      }
      const label = document.createElement('span');
      label.className = 'name';
      label.textContent = e.display;
      b.appendChild(label);
      // The library's shapes are right hands: the left hand takes the
      // mirrored orientation (mirroredOrientation, as the CLI's --hand).
      b.onclick = () => {
        const o = this.orientationOf(e.handshape);
        this.loadHandshape({ ...e.handshape, hand: this.left ? 'left' : 'right' }, this.left ? this.model.mirrorOrientation(o) : o);
        setStatus(`Started from ${e.display}`);
      };
      li.appendChild(b);
      list.appendChild(li);
    }
  }

  // ---- lexicon ----
  content() {
    return { gloss: $('gloss').value, notes: $('notes').value, transcriber: $('transcriber').value,
             dominant: this.handshape() };
  }
  async save(asNew) {
    if (!$('gloss').value.trim()) { setStatus('Give the sign a gloss first', true); $('gloss').focus(); return; }
    if (!this.user) localStorage.setItem('handshape.transcriber', $('transcriber').value);
    try {
      let r;
      if (this.openSign && !asNew) r = await api.reviseSign(this.openSign.id, { ...this.content(), base_revision: this.openSign.revision });
      else r = await api.createSign(this.content());
      this.setOpen(r);
      setStatus(`Saved ${r.gloss}, revision ${r.revision}`);
      await this.loadHistory();
    } catch (e) {
      setStatus(e.status === 409 ? `Not saved: ${e.message}. Open the sign again to see the newer revision.` : `Not saved: ${e.message}`, true);
    }
  }
  setOpen(r) {
    this.openSign = r ? { id: r.sign, revision: r.revision, gloss: r.gloss } : null;
    $('editing').textContent = r ? `Editing sign #${r.sign} “${r.gloss}”, revision ${r.revision}${r.deleted ? ' (deleted)' : ''}` : 'A new sign';
    $('save').textContent = r ? 'Save revision' : 'Save';
    this.markSaved();
  }
  // What a reload would lose: the gloss, the notes and the hand, compared
  // with what was last saved, opened or started from.
  draft() { return JSON.stringify([$('gloss').value, $('notes').value, this.handshape()]); }
  markSaved() { this.saved = this.draft(); }
  unsaved() { return this.draft() !== this.saved; }
  async openSignById(id) {
    try {
      const r = await api.sign(id);
      $('gloss').value = r.gloss;
      $('notes').value = r.notes;
      this.loadHandshape(r.dominant);
      this.setOpen(r);
      await this.loadHistory();
      setStatus(`Opened ${r.gloss}`);
    } catch (e) { setStatus(e.message, true); }
  }
  renderResults(signs, withDistance) {
    const ul = $('sign-results');
    ul.innerHTML = '';
    if (!signs.length) {
      ul.innerHTML = `<li class="meta">No signs found${$('include-library').checked ? '' : ' (library entries left out)'}</li>`;
      return;
    }
    for (const s of signs) {
      const li = document.createElement('li');
      li.dataset.sign = s.sign;
      const seed = isSeed(s);
      if (seed) li.dataset.seed = '';
      li.innerHTML = `<span><strong>${escapeHtml(s.gloss)}</strong>${seed ? ' <span class="badge">library</span>' : ''}` +
        ` <span class="meta">#${s.sign} r${s.revision}` +
        `${withDistance ? ` · ${s.distance.toFixed(1)} mm` : ''}</span></span>`;
      const b = document.createElement('button');
      b.type = 'button';
      b.textContent = 'Open';
      b.onclick = () => this.openSignById(s.sign);
      li.appendChild(b);
      ul.appendChild(li);
    }
  }
  // The user's signs, and the seeded library entries only when asked for.
  ownFirst(signs, limit) {
    const withSeeds = $('include-library').checked;
    return signs.filter(s => withSeeds || !isSeed(s)).slice(0, limit);
  }
  async searchGloss() {
    try {
      const q = $('sign-search').value;
      this.renderResults(this.ownFirst((await api.listSigns(q, SIGN_RESULTS + this.library.length)).signs, SIGN_RESULTS), false);
    } catch (e) { setStatus(e.message, true); }
  }
  async searchShape() {
    // The server ranks every sign, seeds included (POST /api/search/handshape
    // has no filter): ask for enough that the nearest 10 of the user's own
    // are among them whatever the seeds are.
    try {
      const r = await api.nearSigns(this.handshape(), SHAPE_RESULTS + this.library.length);
      this.renderResults(this.ownFirst(r.signs, SHAPE_RESULTS), true);
    } catch (e) { setStatus(e.message, true); }
  }
  async importFile() {
    const file = $('import-file').files[0];
    if (!file) return;
    const format = file.name.toLowerCase().endsWith('.csv') ? 'csv' : 'json';
    const report = $('import-report');
    try {
      const r = await api.importLexicon(await file.text(), format);
      report.textContent = `Imported ${r.imported_signs} signs (${r.imported_revisions} revisions) from ${file.name}`;
    } catch (e) {
      // The server's message ends with the problems it also lists
      // (ImportProblems::summary, "N problems: a; b"): say them once, in the list.
      let message = e.message;
      const first = e.problems.length && e.problems.every(p => message.includes(p)) ? message.indexOf(e.problems[0]) : -1;
      if (first > 0) message = message.slice(0, first).replace(/[\s:;,]+$/, '');
      report.innerHTML = `<span class="warn">${escapeHtml(message)}</span>` +
        (e.problems.length ? '<ul>' + e.problems.map(p => `<li>${escapeHtml(p)}</li>`).join('') + '</ul>' : '');
    }
    $('import-file').value = '';
    const close = document.createElement('button');
    close.type = 'button';
    close.className = 'close';
    close.textContent = 'Close';
    close.onclick = () => { report.innerHTML = ''; $('import-file').focus(); };
    report.prepend(close);
  }

  async loadHistory() {
    const ul = $('history');
    ul.innerHTML = '';
    if (!this.openSign) return;
    const { revisions } = await api.history(this.openSign.id);
    for (const r of revisions.slice().reverse()) {
      const li = document.createElement('li');
      li.dataset.revision = r.revision;
      li.innerHTML = `<span>r${r.revision} <strong>${escapeHtml(r.gloss)}</strong>` +
        `<span class="meta"> ${r.created_at.replace('T', ' ').slice(0, 19)}${r.transcriber ? ' · ' + escapeHtml(r.transcriber) : ''}` +
        `${r.restored_from ? ` · restores r${r.restored_from}` : ''}${r.deleted ? ' · deleted' : ''}</span></span>`;
      const view = document.createElement('button');
      view.type = 'button';
      view.textContent = 'Show';
      view.title = 'Show this revision\'s handshape (nothing is saved)';
      view.onclick = () => this.loadHandshape(r.dominant);
      li.appendChild(view);
      const compare = document.createElement('button');
      compare.type = 'button';
      compare.textContent = 'Compare';
      compare.title = 'Draw this revision\'s handshape over the hand being edited, with the controls that differ';
      compare.onclick = () => this.startCompare(`r${r.revision}`, r.dominant);
      li.appendChild(compare);
      for (const rv of r.reviews || []) {
        const line = document.createElement('div');
        line.className = `review ${rv.verdict}`;
        line.textContent = `${rv.verdict === 'approved' ? 'Approved' : 'Changes asked'} by ${rv.reviewer}` +
          ` ${rv.created_at.replace('T', ' ').slice(0, 19)}${rv.comment ? ': ' + rv.comment : ''}`;
        li.appendChild(line);
      }
      if (this.user && (this.user.role === 'reviewer' || this.user.role === 'admin')) {
        for (const [verdict, label] of [['approved', 'Approve'], ['changes_requested', 'Ask for changes']]) {
          const b = document.createElement('button');
          b.type = 'button';
          b.textContent = label;
          b.title = 'Review this revision (with the comment above)';
          b.onclick = async () => {
            try {
              await api.review(this.openSign.id, r.revision, verdict, $('review-comment').value);
              $('review-comment').value = '';
              setStatus(`Reviewed revision ${r.revision}: ${label.toLowerCase()}`);
              await this.loadHistory();
            } catch (e) { setStatus(e.message, true); }
          };
          li.appendChild(b);
        }
      }
      if (r.revision !== revisions.length) {
        const restore = document.createElement('button');
        restore.type = 'button';
        restore.textContent = 'Restore';
        restore.title = 'Make this revision current again (as a new revision)';
        restore.onclick = async () => {
          try {
            const nr = await api.restore(this.openSign.id, r.revision, $('transcriber').value);
            $('gloss').value = nr.gloss;
            $('notes').value = nr.notes;
            this.loadHandshape(nr.dominant);
            this.setOpen(nr);
            setStatus(`Restored revision ${r.revision} as revision ${nr.revision}`);
            await this.loadHistory();
          } catch (e) { setStatus(e.message, true); }
        };
        li.appendChild(restore);
      }
      ul.appendChild(li);
    }
  }
}

// A control as the page labels it: "Index Fold", "Thumb Across the palm".
function controlLabel(name) {
  const [digit, key] = name.split('.');
  const d = DIGITS.find(x => x.key === digit);
  const c = d && d.controls.find(x => x[0] === key);
  return d && c ? `${d.label} ${c[1]}` : name;
}

// How many signs a gloss search and "With this handshape" list.
const SIGN_RESULTS = 50, SHAPE_RESULTS = 10;
// A sign the studio seeded from the library (seedLexicon in
// src/studio/studio_server.cpp: transcriber "handshape library", notes
// "Handshape library entry '<id>'"), still at its first revision: once a
// user revises it, it is theirs.
function isSeed(s) {
  return s.revision === 1 && s.transcriber === 'handshape library' && String(s.notes).startsWith('Handshape library entry \'');
}

// A small picture of what each control does (SVG, drawn here): the digit at
// two or three values of the control, lightest first, and where + goes.
// Sketches, not the model: segment lengths roughly a finger's 45:25:20 mm.
const INK = ['#b9c7d8', '#7d97b8', '#0b5cad'];
function chain(x, y, dir, lengths, angles) {
  const pts = [[x, y]];
  let a = dir;
  lengths.forEach((l, i) => {
    a += (angles[i] || 0) * Math.PI / 180;
    x += l * Math.cos(a); y += l * Math.sin(a);
    pts.push([x, y]);
  });
  return pts.map(p => p.map(v => v.toFixed(1)).join(',')).join(' ');
}
function sketch(caption, body) {
  return `<svg class="picture" viewBox="0 0 120 64" width="120" height="64" role="img" aria-label="${caption}">` +
    `<rect x="0" y="0" width="120" height="64" fill="none"/>${body}</svg>`;
}
const line = (pts, i) => `<polyline points="${pts}" fill="none" stroke="${INK[i]}" stroke-width="4" stroke-linecap="round" stroke-linejoin="round"/>`;
const text = (x, y, t) => `<text x="${x}" y="${y}" font-size="9" fill="#1d1d1f">${t}</text>`;
const palmSide = '<rect x="4" y="9" width="36" height="10" rx="3" fill="#e8d3c3"/>';
function pictureOf(digit, key) {
  if (digit !== 'thumb') {
    if (key === 'bend')  // side view, palm down: 0, 90 (knuckle), 180 (middle joint too)
      return sketch('a finger folding: at 0, at 90 the knuckle, past 90 the middle joint',
        palmSide + [[0, 0, 0], [90, 0, 0], [90, 90, 0]].map((a, i) => line(chain(40, 14, 0, [22, 13, 10], a), i)).join('') +
        text(88, 17, '0') + text(46, 60, '90') + text(4, 42, '180'));
    if (key === 'hook')  // side view: the knuckle stays, the two outer joints curl
      return sketch('a finger hooking: the knuckle stays straight, the outer joints curl',
        palmSide + [[0, 0, 0], [0, 60, 40], [0, 110, 73]].map((a, i) => line(chain(40, 14, 0, [22, 13, 10], a), i)).join('') +
        text(88, 17, '0') + text(74, 56, '+'));
    // spread: the back of a right hand, fingers up, thumb side left
    return sketch('a finger turning sideways: + toward the little finger',
      '<rect x="40" y="40" width="40" height="22" rx="4" fill="#e8d3c3"/>' +
      [-20, 0, 20].map((a, i) => line(chain(60, 40, -Math.PI / 2, [34], [a]), i)).join('') +
      text(2, 60, 'thumb side') + text(86, 12, '+') + text(30, 12, '−'));
  }
  if (key === 'spread')  // the palm facing you, right hand: the thumb opening away from the index
    return sketch('the thumb opening away from the hand',
      '<rect x="60" y="14" width="34" height="44" rx="4" fill="#e8d3c3"/>' +
      [10, 50, 90].map((a, i) => line(chain(62, 56, -Math.PI / 2, [26, 16], [-a, 0]), i)).join('') +
      text(8, 62, '+ out'));
  if (key === 'bend')  // looking down the fingers: the thumb swinging in front of the palm
    return sketch('the thumb swinging across in front of the palm',
      '<rect x="26" y="8" width="70" height="12" rx="3" fill="#e8d3c3"/>' + text(98, 17, 'palm') +
      [0, 60, 115].map((a, i) => line(chain(28, 20, Math.PI, [24, 16], [-a, 0]), i)).join('') +
      text(56, 54, '+ across'));
  // mcp, ip: the thumb from its side, the joint bending toward the palm
  const bendAt = key === 'mcp' ? [[0, 0, 0], [0, 30, 0], [0, 55, 0]] : [[0, 0, 0], [0, 0, 40], [0, 0, 80]];
  return sketch(key === 'mcp' ? "the thumb's knuckle bending" : "the thumb's tip bending",
    bendAt.map((a, i) => line(chain(10, 30, 0, [30, 28, 22], a), i)).join('') + text(4, 60, '+ toward the palm'));
}

// The wrist's pictures: the forearm (a thick line from the left) and the
// hand at the wrist at three angles, lightest first, with + marked.
function wristPicture(key) {
  const arm = '<line x1="6" y1="34" x2="56" y2="34" stroke="#e8d3c3" stroke-width="12" stroke-linecap="round"/>';
  if (key === 'forearm_rotation')
    return sketch('the forearm turning about its length: + palm down, − palm up',
      arm + '<path d="M 30 16 A 14 8 0 1 1 30 52" fill="none" stroke="#0b5cad" stroke-width="2.5"/>' +
      '<polygon points="26,49 33,55 33,46" fill="#0b5cad"/>' + text(64, 24, '+ palm down') + text(64, 54, '− palm up'));
  const angles = key === 'flexion' ? [-40, 0, 40] : [-25, 0, 20];
  return sketch(key === 'flexion' ? 'the hand bending at the wrist: + toward the palm' : 'the hand tilting at the wrist: + toward the thumb',
    arm + angles.map((a, i) => line(chain(58, 34, 0, [36], [a]), i)).join('') +
    text(96, 62, key === 'flexion' ? '+ palm' : '+ thumb') + text(96, 10, key === 'flexion' ? '− back' : '− pinky'));
}

// The picker's groups, in the order shown.
const LIBRARY_GROUPS = ['Letters', 'Numbers', 'Other handshapes'];

// A library entry as a signer reads it: letters and numbers as they are
// ("T", "10"), other names as words with the letters and numbers in
// capitals ("open_b" -> "open B", "flat_ily" -> "flat ILY"); its group and
// sort key. The entry's id and name stay searchable.
function signerName(name) {
  if (/^[A-Za-z]$/.test(name)) return name.toUpperCase();
  if (/^\d+$/.test(name)) return name;
  return name.split('_').map(w => (w.length === 1 || w === 'ily' ? w.toUpperCase() : w)).join(' ');
}
// The picker's section: the library's own group when the server names it
// (GET /api/library), else from the name's shape.
const GROUP_INDEX = { alphabet: 0, numbers: 1 };
function signerEntry(e) {
  const display = signerName(e.name || e.id);
  const group = e.group ? (GROUP_INDEX[e.group] ?? 2) : /^[A-Z]$/.test(display) ? 0 : /^\d+$/.test(display) ? 1 : 2;
  return { ...e, display, group, key: display.toLowerCase() };
}
// An entry's names in the inventories a transcriber knows, for its hover
// text: "ASL-LEX closed_b · SLPAA B1 · HamNoSys hamflathand hamthumbacrossmod".
const INVENTORY_LABELS = { 'asl-lex': 'ASL-LEX', slpaa: 'SLPAA', hamnosys: 'HamNoSys', common: 'also' };
function inventoryNames(e) {
  return (e.names || []).filter(n => INVENTORY_LABELS[n.inventory])
    .map(n => `${INVENTORY_LABELS[n.inventory]} ${n.name}`).join(' · ');
}

function escapeHtml(s) {
  return String(s).replace(/[&<>"']/g, c => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;', "'": '&#39;' }[c]));
}

// With accounts and nobody signed in, the sign-in form until a sign-in
// succeeds; returns the signed-in user, or null in the single-user mode.
async function signIn() {
  let me = await api.me();
  if (!me.accounts) return null;
  if (!me.user) {
    $('sign-in').hidden = false;
    $('sign-in-name').focus();
    me = await new Promise(resolve => {
      $('sign-in-form').addEventListener('submit', async e => {
        e.preventDefault();
        try {
          resolve(await api.login($('sign-in-name').value, $('sign-in-password').value));
        } catch (err) {
          $('sign-in-error').textContent = err.message;
          $('sign-in-password').select();
        }
      });
    });
    $('sign-in').hidden = true;
    $('sign-in-password').value = '';
  }
  setCsrfToken(me.csrf_token);
  $('account').hidden = false;
  $('signed-in-as').textContent = `Signed in as ${me.user.name} (${me.user.role})`;
  $('sign-out').onclick = async () => {
    try { await api.logout(); } catch (e) { setStatus(e.message, true); return; }
    window.location.reload();
  };
  return me.user;
}

async function start() {
  setStatus('Loading the model…');
  const user = await signIn();
  // Until the studio is up, say why pressing Enter in the form saves nothing
  // (index.html keeps the form from submitting itself).
  const early = e => { e.preventDefault(); setStatus('Not saved: the studio is still loading', true); };
  $('save-form').addEventListener('submit', early);
  const model = await loadModel();
  const view = new HandView($('canvas-holder'), model);
  $('save-form').removeEventListener('submit', early);
  const studio = new Studio(model, view);
  studio.setUser(user);
  studio.setOpen(null);
  // The skinned hand of both sides (capsules until they arrive, or if the
  // server has no mesh), and the library picker.
  await Promise.all([view.loadSkinnedHand('right', '/api/hand.glb?hand=right'),
                     view.loadSkinnedHand('left', '/api/hand.glb?hand=left'),
                     studio.loadLibrary()]);
  studio.markSaved();  // the starting hand is nothing to lose
  // Reloading or leaving with unsaved work asks first.
  window.addEventListener('beforeunload', e => {
    if (!studio.unsaved()) return;
    e.preventDefault();
    e.returnValue = '';
  });
  setStatus('Ready');
  return studio;
}

// Exposed for the browser tests and the latency benchmark (tests/browser/).
window.studio = start().catch(e => { setStatus(`The studio failed to start: ${e.message}`, true); throw e; });
