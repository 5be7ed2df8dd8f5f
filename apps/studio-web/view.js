// The 3D view: the skinned hand (the procedural mesh of src/mesh, served as a
// GLB by /api/hand.glb, the same file `handshape export` writes), its 16
// bones placed by the body transforms the WebAssembly model computes. Until
// the mesh has loaded, or if it cannot be, the bodies are drawn as capsules
// (and the palm as a rounded slab) sized from the model's widths. Renders on
// demand: one frame per change, none while nothing moves.
//
// Frames: the model's palm frame (x out of the palm, y toward the thumb, z
// toward the fingers, mm) is the world frame; the camera's up is +z, so the
// fingers point up on screen.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';

// Landmark pairs spanning each body (MediaPipe order), body order of the model.
const SPANS = [null, [1, 2], [2, 3], [3, 4], [5, 6], [6, 7], [7, 8], [9, 10], [10, 11], [11, 12],
               [13, 14], [14, 15], [15, 16], [17, 18], [18, 19], [19, 20]];


// Framing (frame): room around the landmarks, mm, about a finger's thickness
// (the landmarks are on the bones' axes, the skin is around them).
const FRAME_MARGIN_MM = 15;
// How far the drawn forearm's end reaches past the wrist's centre into the
// palm, mm (buildForearm).
const WRIST_OVERLAP_MM = 10;

// The view presets: where the camera looks from, palm frame (x out of the
// palm, y toward the thumb, z toward the fingers), for a right hand held in
// the citation form (fingers up, palm toward the person watching).
//   viewer: as the person you sign with sees the hand, facing the palm, a
//     little from the thumb side and above: the signer's hand as in a mirror.
//   own: as the signer sees their own hand, from behind and above it, from
//     the body's midline (the thumb's side of a right hand).
const VIEW_DIRECTIONS = {
  viewer: [1, 0.35, 0.25], own: [-1, 0.45, 0.6], palm: [1, 0, 0], side: [0, 1, 0.05], top: [0.05, 0, 1],
};

// Narkowicz's fit of the ACES filmic curve, the native renderer's tone curve
// (src/render/renderer.cpp), in place of three.js's own ACES fit, so that the
// page's hand has the renders' contrast.
THREE.ShaderChunk.tonemapping_pars_fragment = THREE.ShaderChunk.tonemapping_pars_fragment.replace(
  /vec3 CustomToneMapping\( vec3 color \) \{[^}]*\}/,
  'vec3 CustomToneMapping( vec3 color ) { color *= toneMappingExposure; ' +
  'return saturate( ( color * ( 2.51 * color + 0.03 ) ) / ( color * ( 2.43 * color + 0.59 ) + 0.14 ) ); }');

const srgb = c => new THREE.Color().setRGB(c[0], c[1], c[2], THREE.SRGBColorSpace);
const linear = (c, k = 1) => new THREE.Color().setRGB(k * c[0], k * c[1], k * c[2], THREE.LinearSRGBColorSpace);

export class HandView {
  constructor(holder, model) {
    this.model = model;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    this.renderer.toneMapping = THREE.CustomToneMapping;
    holder.appendChild(this.renderer.domElement);
    this.holder = holder;
    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(35, 1, 5, 5000);
    this.camera.up.set(0, 0, 1);
    this.scene.add(this.camera);
    this.light(model.look);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.target.set(0, 0, 85);
    this.controls.addEventListener('change', () => this.requestRender());
    this.frameListeners = [];
    this.pending = false;
    this.frames = 0;
    this.buildHandRoot();
    this.buildHand();
    this.skinned = { right: null, left: null };  // loaded GLB hands, per side
    this.left = false;
    this.lastPose = null;
    new ResizeObserver(() => this.resize()).observe(holder);
    this.resize();
    this.setView('viewer');
  }

  /// The native renders' look (mesh/hand_look.h, through the WebAssembly
  /// model's hs_look_json): their backdrop, and their rig of three lights
  /// fixed to the camera, so the hand is lit alike from every view, plus a
  /// sky/ground ambient about the view's up. three.js's diffuse term divides
  /// by pi where the native shader does not, hence the factor pi.
  light(look) {
    const gradient = document.createElement('canvas');
    gradient.width = 1;
    gradient.height = 64;
    const g = gradient.getContext('2d');
    const fill = g.createLinearGradient(0, 0, 0, 64);
    const css = c => `rgb(${c.map(v => Math.round(255 * v)).join(',')})`;
    fill.addColorStop(0, css(look.background_top_srgb));
    fill.addColorStop(1, css(look.background_bottom_srgb));
    g.fillStyle = fill;
    g.fillRect(0, 0, 1, 64);
    this.scene.background = new THREE.CanvasTexture(gradient);
    this.scene.background.colorSpace = THREE.SRGBColorSpace;
    for (const l of look.lights) {
      const light = new THREE.DirectionalLight(linear(l.radiance, Math.PI), 1);
      light.position.set(...l.toward_light);  // camera space: x right, y up, toward the viewer +z
      this.camera.add(light);
      this.camera.add(light.target);  // at the camera: the light shines along -toward_light
    }
    const a = look.ambient;
    this.ambient = new THREE.HemisphereLight(linear(a.sky), linear(a.ground), Math.PI * a.strength);
    this.scene.add(this.ambient);
  }
  buildHand() {
    const info = this.model.info;
    const neutral = this.model.pose(info.controls.map(c => c.neutral), false);
    const lm = i => new THREE.Vector3(neutral.landmarks[3 * i], neutral.landmarks[3 * i + 1], neutral.landmarks[3 * i + 2]);
    const skin = new THREE.MeshStandardMaterial({ color: srgb(this.model.look.skin_srgb), roughness: 0.6 });
    // The collision capsules' radii, from the model (wasm: partRadii,
    // library/collision.h): body b's radius, mm; the palm is the slab below.
    const r = info.capsule_radii;
    this.bodies = [];
    for (let b = 0; b < this.model.bodyCount; ++b) {
      const group = new THREE.Group();
      group.matrixAutoUpdate = false;
      let mesh;
      if (b === 0) {
        // Palm: a slab from the wrist to the knuckles, as wide as the MCP row
        // plus a finger, in the palm frame.
        const mcps = [5, 9, 13, 17].map(lm);
        const ys = mcps.map(p => p.y), zs = mcps.map(p => p.z);
        const width = Math.max(...ys) - Math.min(...ys) + 2 * r[4];
        const length = Math.max(...zs);
        const thick = 0.3 * info.hand_breadth;
        const geo = new THREE.CapsuleGeometry(thick / 2, length - thick, 6, 16);
        geo.rotateX(Math.PI / 2);
        geo.scale(1, width / thick, 1);
        geo.translate(-thick * 0.15, (Math.max(...ys) + Math.min(...ys)) / 2, length / 2);
        mesh = new THREE.Mesh(geo, skin);
      } else {
        const [a, c] = SPANS[b];
        const len = lm(a).distanceTo(lm(c));
        const rad = r[b];
        const geo = new THREE.CapsuleGeometry(rad, Math.max(len - rad, 0.1), 6, 16);
        geo.rotateX(Math.PI / 2);  // three's capsule runs along y; the bones along z
        geo.translate(0, 0, len / 2 - rad / 2);
        mesh = new THREE.Mesh(geo, skin);
      }
      mesh.name = info.body_names[b];
      group.add(mesh);
      this.hand.add(group);
      this.bodies.push({ group, mesh });
    }
  }

  /// Draws a second hand, translucent, over the one being edited (Compare,
  /// docs/studio.md): the capsule stand-in of the bodies (model output as for
  /// setPose), in a colour apart from the skin, so that where the two hands
  /// differ shows at a glance. Null clears it.
  setGhost(bodies, left) {
    if (!bodies && !this.ghost) return;
    if (!this.ghost) {
      const material = new THREE.MeshStandardMaterial({ color: 0x2f6fd0, roughness: 0.5, transparent: true,
                                                         opacity: 0.38, depthWrite: false });
      this.ghost = this.bodies.map(({ mesh }) => {
        const group = new THREE.Group();
        group.matrixAutoUpdate = false;
        const m = new THREE.Mesh(mesh.geometry, material);
        m.name = `ghost ${mesh.name}`;
        m.renderOrder = 1;  // after the opaque hand, so it blends over it
        group.add(m);
        this.hand.add(group);
        return { group, mesh: m };
      });
    }
    const q = new THREE.Quaternion(), p = new THREE.Vector3(), s = new THREE.Vector3(1, 1, 1);
    for (let b = 0; b < this.ghost.length; ++b) {
      const g = this.ghost[b].group;
      g.visible = !!bodies;
      if (!bodies) continue;
      const o = 7 * b;
      p.set(bodies[o], bodies[o + 1], bodies[o + 2]);
      q.set(bodies[o + 4], bodies[o + 5], bodies[o + 6], bodies[o + 3]);
      g.matrix.compose(p, q, s);
      g.matrixWorldNeedsUpdate = true;
    }
    this.ghost[0].mesh.scale.y = left ? -1 : 1;
    this.requestRender();
  }

  /// True while a compared hand is drawn.
  ghostVisible() { return !!this.ghost && this.ghost[0].group.visible; }

  /// Loads the skinned hand of one side from `url` (a GLB whose skin joints
  /// are the 16 bodies in model order, bound in the neutral handshape, then
  /// the forearm, which carries no vertex: docs/file_formats.md, "glTF").
  /// Resolves to true once it is shown, false if it could not be loaded (the
  /// capsules stay).
  async loadSkinnedHand(side, url) {
    let gltf;
    try {
      gltf = await new GLTFLoader().loadAsync(url);
    } catch (e) {
      console.warn(`hand mesh unavailable (${url}): ${e.message}`);
      return false;
    }
    let mesh = null;
    gltf.scene.traverse(o => { if (o.isSkinnedMesh && !mesh) mesh = o; });
    if (!mesh || mesh.skeleton.bones.length < this.model.bodyCount) return false;
    // Bind: bone b's world matrix is set each pose to
    //   P_b · N_b⁻¹ · F · W_b,
    // where P_b is the body's transform now and N_b in the neutral handshape
    // (both from the WebAssembly model, palm frame, mm), W_b the bone's world
    // matrix in the file's own space (glTF: metres, y up) and F the map from
    // that space to the palm frame. The skinning then moves each vertex by
    // P_b · N_b⁻¹ in the palm frame, whatever the file's units and axes.
    gltf.scene.updateMatrixWorld(true);
    const neutral = this.model.pose(this.model.info.controls.map(c => c.neutral), side === 'left');
    const fileToPalm = new THREE.Matrix4().makeBasis(
      new THREE.Vector3(0, 0, 1), new THREE.Vector3(1, 0, 0), new THREE.Vector3(0, 1, 0));
    // glTF is y-up: the file's (x, y, z) are the palm frame's (y, z, x), in
    // metres (formats/gltf.cpp, palmToYUp).
    fileToPalm.transpose().premultiply(new THREE.Matrix4().makeScale(1000, 1000, 1000));
    // The bodies' bones; the forearm's stays where the file put it (no vertex
    // follows it).
    const bones = mesh.skeleton.bones.slice(0, this.model.bodyCount);
    const fromNeutral = [];
    for (let b = 0; b < bones.length; ++b) {
      const n = this.bodyMatrix(neutral.bodies, b);
      fromNeutral.push(n.invert().multiply(fileToPalm).multiply(bones[b].matrixWorld));
    }
    // The bones hang directly under the hand's root (buildHandRoot), so their
    // matrix is their place in the palm frame.
    for (const bone of bones) {
      this.hand.attach(bone);
      bone.matrixAutoUpdate = false;
    }
    mesh.removeFromParent();
    mesh.frustumCulled = false;  // its bounds are those of the bind pose
    // The file's colours: skin and nails per vertex (COLOR_0, the same look
    // as the native renders; docs/file_formats.md, "glTF").
    mesh.material = new THREE.MeshStandardMaterial({ vertexColors: !!mesh.geometry.attributes.color, roughness: 0.6,
                                                     metalness: 0 });
    if (!mesh.geometry.attributes.color) mesh.material.color = srgb(this.model.look.skin_srgb);
    mesh.visible = false;
    this.scene.add(mesh);
    this.skinned[side] = { mesh, bones, fromNeutral };
    if (this.lastPose) this.setPose(this.lastPose, this.left);
    return true;
  }

  bodyMatrix(bodies, b) {
    const o = 7 * b;
    return new THREE.Matrix4().compose(
      new THREE.Vector3(bodies[o], bodies[o + 1], bodies[o + 2]),
      new THREE.Quaternion(bodies[o + 4], bodies[o + 5], bodies[o + 6], bodies[o + 3]),
      new THREE.Vector3(1, 1, 1));
  }

  /// Places every body from the model's output (16 × position + quaternion
  /// w, x, y, z). A left hand's bodies are mirrored by the model; the left
  /// skinned hand is the mirrored mesh, and the capsules' off-centre palm
  /// slab is mirrored here to match.
  setPose(bodies, left) {
    this.lastPose = Float64Array.from(bodies);
    this.left = left;
    const q = new THREE.Quaternion(), p = new THREE.Vector3(), s = new THREE.Vector3(1, 1, 1);
    const skinned = this.skinned[left ? 'left' : 'right'];
    for (const side of ['left', 'right'])
      if (this.skinned[side]) this.skinned[side].mesh.visible = this.skinned[side] === skinned;
    for (let b = 0; b < this.bodies.length; ++b) {
      const o = 7 * b;
      p.set(bodies[o], bodies[o + 1], bodies[o + 2]);
      q.set(bodies[o + 4], bodies[o + 5], bodies[o + 6], bodies[o + 3]);
      this.bodies[b].group.matrix.compose(p, q, s);
      this.bodies[b].group.matrixWorldNeedsUpdate = true;
      this.bodies[b].group.visible = !skinned;
      if (skinned) {
        const bone = skinned.bones[b];
        bone.matrix.compose(p, q, s).multiply(skinned.fromNeutral[b]);
        bone.matrixWorldNeedsUpdate = true;
      }
    }
    this.bodies[0].mesh.scale.y = left ? -1 : 1;
    this.requestRender();
  }

  /// Frames the hand: the camera keeps its direction and moves so that the
  /// sphere around `landmarks` (21 × 3, mm, palm frame), with a finger's
  /// thickness to spare, fills the view. A fist is then as large as a flat
  /// hand, not a small shape low in the picture. Called when a whole
  /// handshape is loaded and by the view presets, not while a slider moves
  /// (the hand must stay still under the signer's hand).
  frame(landmarks) {
    const pts = [];
    this.hand.updateMatrix();  // the landmarks are in the palm frame; the root orients it
    for (let i = 0; i + 2 < landmarks.length; i += 3) pts.push(new THREE.Vector3(landmarks[i], landmarks[i + 1], landmarks[i + 2]).applyMatrix4(this.hand.matrix));
    const box = new THREE.Box3().setFromPoints(pts);
    const centre = box.getCenter(new THREE.Vector3());
    const radius = Math.max(...pts.map(p => p.distanceTo(centre))) + FRAME_MARGIN_MM;
    const vertical = THREE.MathUtils.degToRad(this.camera.fov) / 2;
    const half = Math.min(vertical, Math.atan(Math.tan(vertical) * this.camera.aspect));
    const dir = this.camera.position.clone().sub(this.controls.target).normalize();
    this.controls.target.copy(centre);
    this.camera.position.copy(centre).addScaledVector(dir, radius / Math.sin(half));
    this.camera.lookAt(centre);
    this.controls.update();
    this.requestRender();
  }

  /// A preset direction (VIEW_DIRECTIONS); with `landmarks`, framed on them
  /// (frame). A left hand's presets are the mirror images of a right's.
  setView(name, landmarks) {
    const d = 400, t = this.controls.target;
    const dir = [...(VIEW_DIRECTIONS[name] || VIEW_DIRECTIONS.viewer)];
    if (this.left) dir[1] = -dir[1];
    const v = new THREE.Vector3(...dir).normalize().multiplyScalar(d);
    this.camera.up.set(...(name === 'top' ? [-1, 0, 0] : [0, 0, 1]));
    this.camera.position.copy(t).add(v);
    this.camera.lookAt(t);
    this.controls.update();
    if (landmarks) this.frame(landmarks);
    this.requestRender();
  }

  resize() {
    const w = Math.max(this.holder.clientWidth, 1), h = Math.max(this.holder.clientHeight, 1);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.requestRender();
  }

  requestRender() {
    if (this.pending) return;
    this.pending = true;
    requestAnimationFrame(() => {
      this.pending = false;
      // The ambient's sky is the view's up (camera space y), as in the native
      // shader: with the lights, it turns with the camera.
      this.camera.updateMatrixWorld();
      this.ambient.position.setFromMatrixColumn(this.camera.matrixWorld, 1);
      this.renderer.render(this.scene, this.camera);
      ++this.frames;
      for (const f of this.frameListeners) f(this.renderer);
    });
  }

  /// Calls f(renderer) after each rendered frame (tests, the latency benchmark).
  onFrame(f) { this.frameListeners.push(f); }

  // ---- the hand's orientation and the forearm (docs/studio.md, "Wrist and
  // forearm"; docs/conventions.md, "Orientation") ----

  /// The hand's root: every body, bone and compared body hangs under it in
  /// the palm frame, and it turns the palm frame to the hand's orientation.
  /// The view's world is the palm frame of the citation form (fingers up,
  /// palm forward), so a hand in its citation orientation is drawn exactly
  /// as before and the camera presets keep their meaning; any other
  /// orientation turns the hand (and its forearm) in front of the camera.
  buildHandRoot() {
    this.hand = new THREE.Group();
    this.hand.name = 'hand root';
    this.scene.add(this.hand);
    // World (citation palm frame) from the signer's space: the inverse of
    // the citation form's signer_from_palm, from the model itself.
    const c = this.model.orient([0, 1, 0, 0, 0, 1, 0, 0, 0], false).signerFromPalm;
    this.worldFromSigner = new THREE.Quaternion(c[1], c[2], c[3], c[0]).invert();
    this.forearm = this.buildForearm();
    this.hand.add(this.forearm);
  }

  /// The forearm behind the wrist (the paper's model ends at the wrist; the
  /// forearm shows where the wrist angles put it): a flattened capsule along
  /// the forearm frame's −z from the wrist's centre, as wide as a wrist
  /// across the thumb side (y) and thinner through the palm (x). Sizes from
  /// the hand's breadth: 0.66 of it across and 0.45 thick (an adult's wrist
  /// is roughly 55 mm across and 38 mm thick; a drawing, not a measurement
  /// of the model, which has no forearm geometry); 170 mm of it is drawn,
  /// the part that shows under the hand, its rounded end reaching
  /// WRIST_OVERLAP_MM into the palm so that no gap opens at the wrist.
  buildForearm() {
    const breadth = this.model.info.hand_breadth;
    const width = 0.66 * breadth, thick = 0.45 * breadth, length = 170;
    const geo = new THREE.CapsuleGeometry(width / 2, length, 6, 20);
    geo.rotateX(Math.PI / 2);  // along z
    geo.scale(thick / width, 1, 1);
    geo.translate(0, 0, -length / 2 - width / 2 + WRIST_OVERLAP_MM);
    // The skin of the look (mesh/hand_look.h), as the hand's.
    const mesh = new THREE.Mesh(geo, new THREE.MeshStandardMaterial({ color: srgb(this.model.look.skin_srgb), roughness: 0.6 }));
    mesh.name = 'forearm';
    const group = new THREE.Group();
    group.name = 'forearm';
    group.matrixAutoUpdate = false;
    group.add(mesh);
    return group;
  }

  /// Orients the hand: `placement` is the model's (model.orient: the
  /// signer-from-palm quaternion and the forearm's place in the palm frame),
  /// `position` the wrist's centre in the signer's space, mm (a spelled J or
  /// Z moves it; [0, 0, 0] otherwise).
  setOrientation(placement, position = [0, 0, 0]) {
    const q = placement.signerFromPalm;
    this.hand.quaternion.copy(this.worldFromSigner).multiply(new THREE.Quaternion(q[1], q[2], q[3], q[0]));
    this.hand.position.set(...position).applyQuaternion(this.worldFromSigner);
    const f = placement.forearm;
    this.forearm.matrix.compose(new THREE.Vector3(...f.position),
                                new THREE.Quaternion(f.quaternion[1], f.quaternion[2], f.quaternion[3], f.quaternion[0]),
                                new THREE.Vector3(1, 1, 1));
    this.forearm.matrixWorldNeedsUpdate = true;
    this.requestRender();
  }
}
