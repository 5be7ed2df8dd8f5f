// The hand model in the page: the project's C++ compiled to WebAssembly
// (wasm/handshape_wasm.cpp), the same code as the `handshape` CLI. One call
// per pose, into buffers allocated once.
import createHandshapeModel from '/wasm/handshape_model.js';

export async function loadModel() {
  const M = await createHandshapeModel();
  const info = JSON.parse(M.UTF8ToString(M._hs_model_json()));
  // Skin, nails, backdrop and lights: the native renders' look (view.js).
  const look = JSON.parse(M.UTF8ToString(M._hs_look_json()));
  const controlCount = M._hs_control_count();
  const bodyCount = M._hs_body_count();
  const landmarkCount = M._hs_landmark_count();
  const input = M._malloc(8 * controlCount);
  const bodies = M._malloc(8 * 7 * bodyCount);
  const landmarks = M._malloc(8 * 3 * landmarkCount);
  const clamps = M._malloc(8 * 3 * controlCount);
  const orientIn = M._malloc(8 * 9), orientOut = M._malloc(8 * 9);
  const placement = M._malloc(8 * 20), wristClamps = M._malloc(8 * 9);
  const TEXT_BYTES = 4096, text = M._malloc(TEXT_BYTES);
  return {
    info,  // modelJson + controls [{name, min, max, neutral}], wrist [same], body_names, body_parents
    look,  // mesh/hand_look.h as JSON
    controlCount, bodyCount, landmarkCount,
    /// values: 16 degrees in control order; left: boolean. Returns views that
    /// stay valid until the next call.
    pose(values, left) {
      M.HEAPF64.set(values, input / 8);
      const n = M._hs_pose(input, left ? 1 : 0, bodies, landmarks, clamps);
      const h = M.HEAPF64;  // re-read after the call: memory may have grown
      const out = [];
      for (let i = 0; i < n; ++i) {
        const k = clamps / 8 + 3 * i;
        out.push({ control: info.controls[h[k]].name, asked: h[k + 1], used: h[k + 2] });
      }
      return {
        bodies: h.subarray(bodies / 8, bodies / 8 + 7 * bodyCount),
        landmarks: h.subarray(landmarks / 8, landmarks / 8 + 3 * landmarkCount),
        clamps: out,
      };
    },
    /// The hand's placement from its orientation (9 numbers: fingers x, y,
    /// z, palm x, y, z in the signer's space, wrist flexion, deviation,
    /// forearm rotation in degrees), as `handshape pose` computes it
    /// (hs_orient): {signerFromPalm: quaternion [w, x, y, z], forearm:
    /// {position, quaternion} in the palm frame, wrist: the three values
    /// used, fingers, palm: made perpendicular, clamps: [{name, asked,
    /// used}]}, or {error} when the directions are not an orientation.
    orient(orientation, left) {
      M.HEAPF64.set(orientation, orientIn / 8);
      const n = M._hs_orient(orientIn, left ? 1 : 0, placement, wristClamps);
      if (n < 0) return { error: M.UTF8ToString(M._hs_last_error()) };
      const h = M.HEAPF64, p = Array.from(h.subarray(placement / 8, placement / 8 + 20));
      const out = [];
      for (let i = 0; i < n; ++i) {
        const k = wristClamps / 8 + 3 * i;
        out.push({ name: info.wrist[h[k]].name, asked: h[k + 1], used: h[k + 2] });
      }
      return { signerFromPalm: p.slice(0, 4), forearm: { position: p.slice(4, 7), quaternion: p.slice(7, 11) },
               wrist: p.slice(11, 14), fingers: p.slice(14, 17), palm: p.slice(17, 20), clamps: out };
    },
    /// A handshape/1 "orientation" block (object) to the 9 numbers above
    /// (parseOrientationJson: named directions or vectors); throws with the
    /// model's message when it is not one.
    orientationFromJson(block) {
      const json = JSON.stringify(block);
      if (M.lengthBytesUTF8(json) + 1 > TEXT_BYTES) throw new Error('orientation: too long');
      M.stringToUTF8(json, text, TEXT_BYTES);
      if (M._hs_orientation_from_json(text, orientOut) !== 0) throw new Error(M.UTF8ToString(M._hs_last_error()));
      return Array.from(M.HEAPF64.subarray(orientOut / 8, orientOut / 8 + 9));
    },
    /// The 9 numbers as a handshape/1 "orientation" block (directions by
    /// name when they are named ones, toJson); null when not an orientation.
    orientationToJson(orientation) {
      M.HEAPF64.set(orientation, orientIn / 8);
      const s = M.UTF8ToString(M._hs_orientation_to_json(orientIn));
      return s ? JSON.parse(s) : null;
    },
    /// The same orientation for the other hand (mirroredOrientation).
    mirrorOrientation(orientation) {
      M.HEAPF64.set(orientation, orientIn / 8);
      M._hs_mirror_orientation(orientIn, orientOut);
      return Array.from(M.HEAPF64.subarray(orientOut / 8, orientOut / 8 + 9));
    },
  };
}
