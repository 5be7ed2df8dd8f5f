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
  return {
    info,  // modelJson + controls [{name, min, max, neutral}], body_names, body_parents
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
  };
}
