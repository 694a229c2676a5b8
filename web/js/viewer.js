// Every 3D picture of the page comes from ONE WebGL renderer: browsers allow a
// page about 16 live WebGL contexts, and a result grid alone can hold more
// previews than that. A View owns a scene, a camera and a plain 2D canvas in
// the page; drawing renders the scene into a corner of the shared renderer and
// copies the pixels to the view's canvas. Views are drawn on demand (a drag, a
// key, a resize), a few per animation frame, never in a loop.
import * as THREE from "/vendor/three.module.js";

export const colours = {
  maximum: new THREE.Color("#e8590c"),
  saddle: new THREE.Color("#1c7ed6"),
  query: new THREE.Color("#b8c4d6"),
  model: new THREE.Color("#d8c8b0"),
  plain: new THREE.Color("#c9ccd1"),
  highlight: new THREE.Color("#ffd43b"),
};

let shared = null;
let unavailable = null; // why there is no WebGL, once creating the renderer failed

function renderer(width, height) {
  if (!shared) {
    shared = new THREE.WebGLRenderer({ antialias: true, alpha: false, preserveDrawingBuffer: true });
    shared.setPixelRatio(1);
    shared.setScissorTest(true);
    shared.setSize(256, 256, false);
    // A lost context (a GPU reset, too many pages) comes back by itself;
    // every view is then drawn again.
    shared.domElement.addEventListener("webglcontextlost", (e) => e.preventDefault());
    shared.domElement.addEventListener("webglcontextrestored", () => live.forEach((v) => v.redraw()));
  }
  const size = shared.getSize(new THREE.Vector2());
  if (size.x < width || size.y < height) shared.setSize(Math.max(size.x, width), Math.max(size.y, height), false);
  return shared;
}

const dirty = new Set();
let scheduled = false;

function schedule(view) {
  dirty.add(view);
  if (scheduled) return;
  scheduled = true;
  requestAnimationFrame(() => {
    scheduled = false;
    const views = [...dirty];
    dirty.clear();
    for (const v of views) if (v.canvas.isConnected) v.drawNow();
  });
}

const live = new Set();

/// Frees the GPU buffers of every view whose canvas has left the page.
export function sweep() {
  for (const view of live) {
    if (view.canvas.isConnected) continue;
    live.delete(view);
    resizes.unobserve(view.canvas);
    view.scene.traverse((o) => {
      if (o.geometry && o.geometry !== sphere && o.geometry !== octahedron && o.geometry !== rodGeometry) o.geometry.dispose();
      if (o.material) o.material.dispose();
    });
  }
}

const resizes = new ResizeObserver((entries) => {
  for (const entry of entries) entry.target.topomatchView?.redraw();
});

/// A BufferGeometry of a decoded display mesh, with smooth normals.
function geometryOf(mesh) {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute("position", new THREE.BufferAttribute(mesh.positions, 3));
  geometry.setIndex(new THREE.BufferAttribute(mesh.indices, 1));
  geometry.computeVertexNormals();
  geometry.computeBoundingBox();
  geometry.computeBoundingSphere();
  return geometry;
}

/// A model placed for viewing: its mesh centred on its bounding box and
/// scaled to radius 1, and a `frame` group in the mesh's own coordinates, so
/// that the API's point positions (model coordinates) can be added to it.
export class Placed {
  constructor(mesh, colour) {
    this.geometry = geometryOf(mesh);
    const box = this.geometry.boundingBox;
    const centre = box.getCenter(new THREE.Vector3());
    const radius = Math.max(box.getSize(new THREE.Vector3()).length() / 2, 1e-9);
    this.radius = radius;
    this.turn = new THREE.Group(); // orientation, shared between views that compare
    this.frame = new THREE.Group(); // model coordinates
    this.frame.scale.setScalar(1 / radius);
    this.frame.position.copy(centre).multiplyScalar(-1 / radius);
    this.turn.add(this.frame);
    const material = new THREE.MeshStandardMaterial({ color: colour, roughness: 0.75, metalness: 0.0, side: THREE.DoubleSide });
    this.surface = new THREE.Mesh(this.geometry, material);
    this.frame.add(this.surface);
  }

  /// Model coordinates to world coordinates (after the view's turn).
  world(position) {
    return this.frame.localToWorld(new THREE.Vector3(position[0], position[1], position[2]));
  }
}

const sphere = new THREE.SphereGeometry(1, 16, 12);
const octahedron = new THREE.OctahedronGeometry(1, 0);

/// A marker for a topological point, `size` of the model's radius 1.
export function marker(placed, point, { matched = true, size = 0.045 } = {}) {
  const colour = colours[point.kind] ?? colours.highlight;
  const material = matched
    ? new THREE.MeshStandardMaterial({ color: colour, roughness: 0.4, emissive: colour, emissiveIntensity: 0.25 })
    : new THREE.MeshBasicMaterial({ color: colour.clone().multiplyScalar(0.8), wireframe: true });
  const m = new THREE.Mesh(matched ? sphere : octahedron, material);
  m.position.set(point.position[0], point.position[1], point.position[2]);
  // Hollow and larger, so that a point without a partner stands out around the surface.
  m.scale.setScalar((matched ? size : size * 1.9) * placed.radius);
  // A faint copy drawn through the surface, so that a point behind the
  // model (a saddle inside a junction, a tip on the far side) is still seen.
  const ghost = new THREE.Mesh(m.geometry, new THREE.MeshBasicMaterial({
    color: colour, wireframe: !matched, transparent: true, opacity: matched ? 0.3 : 0.55, depthTest: false, depthWrite: false }));
  ghost.renderOrder = 1;
  m.add(ghost);
  placed.frame.add(m);
  return m;
}

/// One picture on the page. `canvas` is a 2D canvas the view draws into;
/// dragging on it (or the arrow keys, + and -, 0 to reset, when it has the
/// focus) turns every placed model the same way and zooms.
export class View {
  constructor(canvas, { background = "#f4f5f7", distance = 3.6, label = "3D view", wheelZooms = true } = {}) {
    this.wheelZooms = wheelZooms;
    this.canvas = canvas;
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(background);
    this.camera = new THREE.PerspectiveCamera(32, 1, 0.05, 100);
    this.home = distance;
    this.camera.position.set(0, 0, distance);
    this.scene.add(new THREE.HemisphereLight("#ffffff", "#8a8f99", 1.6));
    const key = new THREE.DirectionalLight("#ffffff", 1.9);
    key.position.set(2, 3, 4);
    this.scene.add(key);
    this.orientation = new THREE.Quaternion().setFromEuler(new THREE.Euler(-0.35, 0.6, 0));
    this.homeOrientation = this.orientation.clone();
    this.placed = [];
    // Hooks: layout(aspect) places the models, beforeDraw() moves what
    // follows them, afterDraw() reads the result (screen positions).
    this.layout = null;
    this.beforeDraw = null;
    this.afterDraw = null;
    canvas.tabIndex = 0;
    canvas.setAttribute("role", "img");
    canvas.setAttribute("aria-label", label + " (drag or arrow keys to turn; + and −, a pinch" +
      (wheelZooms ? " or the wheel" : "") + " to zoom; 0 to reset)");
    canvas.topomatchView = this;
    this.#controls();
    resizes.observe(canvas);
    live.add(this);
  }

  add(placed, offset = [0, 0, 0]) {
    if (!live.has(this)) return placed; // swept: its page went before its mesh came
    placed.turn.position.set(...offset);
    placed.turn.quaternion.copy(this.orientation);
    this.scene.add(placed.turn);
    this.placed.push(placed);
    this.redraw();
    return placed;
  }

  redraw() {
    schedule(this);
  }

  turn(dx, dy) {
    const q = new THREE.Quaternion()
      .setFromAxisAngle(new THREE.Vector3(0, 1, 0), dx)
      .multiply(new THREE.Quaternion().setFromAxisAngle(new THREE.Vector3(1, 0, 0), dy));
    this.orientation.premultiply(q).normalize();
    this.#changed();
  }

  zoom(factor) {
    const d = THREE.MathUtils.clamp(this.camera.position.z * factor, this.home * 0.3, this.home * 3);
    this.camera.position.z = d;
    this.#changed();
  }

  reset() {
    this.orientation.copy(this.homeOrientation);
    this.camera.position.z = this.home;
    this.#changed();
  }

  #changed() {
    for (const p of this.placed) p.turn.quaternion.copy(this.orientation);
    this.redraw();
  }

  /// The canvas-pixel (CSS) position of a world point, for hit tests.
  screen(world) {
    const p = world.clone().project(this.camera);
    return { x: ((p.x + 1) / 2) * this.canvas.clientWidth, y: ((1 - p.y) / 2) * this.canvas.clientHeight };
  }

  drawNow() {
    if (!this.placed.length) return; // nothing to show yet: the box's own background stands in
    if (unavailable) return this.#refuse();
    const dpr = Math.min(window.devicePixelRatio || 1, 2);
    const w = Math.max(1, Math.round(this.canvas.clientWidth * dpr));
    const hgt = Math.max(1, Math.round(this.canvas.clientHeight * dpr));
    if (this.canvas.width !== w) this.canvas.width = w;
    if (this.canvas.height !== hgt) this.canvas.height = hgt;
    let r;
    try {
      r = renderer(w, hgt);
    } catch (e) {
      unavailable = e.message || String(e);
      return this.#refuse();
    }
    const full = r.getSize(new THREE.Vector2());
    const aspect = w / hgt;
    this.layout?.(aspect);
    this.beforeDraw?.();
    // The field of view that shows the content's half extents (a unit
    // sphere by default) at the home distance, whichever side is shorter.
    const extent = this.extent ?? { w: 1, h: 1 };
    const half = Math.max(extent.h, extent.w / aspect) * 1.08;
    this.camera.aspect = aspect;
    this.camera.fov = THREE.MathUtils.radToDeg(2 * Math.atan(half / this.home));
    this.camera.updateProjectionMatrix();
    r.setViewport(0, 0, w, hgt);
    r.setScissor(0, 0, w, hgt);
    r.render(this.scene, this.camera);
    const context = this.canvas.getContext("2d");
    context.drawImage(r.domElement, 0, full.y - hgt, w, hgt, 0, 0, w, hgt);
    this.canvas.dataset.drawn = String(Number(this.canvas.dataset.drawn ?? 0) + 1);
    this.afterDraw?.();
  }

  /// The view's place says why there is no picture, once.
  #refuse() {
    if (this.canvas.dataset.failed) return;
    this.canvas.dataset.failed = "1";
    const note = document.createElement("p");
    note.className = "error small";
    note.textContent = "No 3D view: this browser gave no WebGL (" + unavailable + ")";
    this.canvas.after(note);
  }

  #controls() {
    const c = this.canvas;
    // One pointer turns, two (a pinch) zoom by the change of their distance.
    const down = new Map();
    const spread = () => {
      const [p, q] = [...down.values()];
      return Math.hypot(p.x - q.x, p.y - q.y) || 1;
    };
    let pinch = 0;
    c.addEventListener("pointerdown", (e) => {
      down.set(e.pointerId, { x: e.clientX, y: e.clientY });
      c.setPointerCapture(e.pointerId);
      if (down.size === 2) pinch = spread();
    });
    c.addEventListener("pointermove", (e) => {
      const last = down.get(e.pointerId);
      if (!last) return;
      const dx = e.clientX - last.x, dy = e.clientY - last.y;
      down.set(e.pointerId, { x: e.clientX, y: e.clientY });
      if (down.size === 1) {
        this.turn(dx * 0.01, dy * 0.01);
      } else if (down.size === 2) {
        const now = spread();
        this.zoom(pinch / now);
        pinch = now;
      }
    });
    const end = (e) => down.delete(e.pointerId);
    c.addEventListener("pointerup", end);
    c.addEventListener("pointercancel", end);
    // A grid of previews must still scroll under the wheel: only the large
    // views take it for zooming.
    if (this.wheelZooms) {
      c.addEventListener(
        "wheel",
        (e) => {
          e.preventDefault();
          this.zoom(Math.exp(e.deltaY * 0.001));
        },
        { passive: false },
      );
    }
    c.addEventListener("keydown", (e) => {
      const step = Math.PI / 12;
      const keys = {
        ArrowLeft: () => this.turn(-step, 0),
        ArrowRight: () => this.turn(step, 0),
        ArrowUp: () => this.turn(0, -step),
        ArrowDown: () => this.turn(0, step),
        "+": () => this.zoom(1 / 1.15),
        "=": () => this.zoom(1 / 1.15),
        "-": () => this.zoom(1.15),
        0: () => this.reset(),
      };
      if (keys[e.key]) {
        e.preventDefault();
        keys[e.key]();
      }
    });
  }
}

/// Rods between pairs of world points, re-placed by set(): a WebGL line is
/// one pixel wide whatever one asks, too thin to see or to point at.
export class Links {
  constructor(scene, count, radius = 0.009) {
    this.radius = radius;
    this.rods = [];
    for (let i = 0; i < count; ++i) {
      const rod = new THREE.Mesh(rodGeometry, new THREE.MeshBasicMaterial({ color: "#888888" }));
      rod.frustumCulled = false;
      scene.add(rod);
      this.rods.push(rod);
    }
  }

  set(i, from, to, colour, thick = 1) {
    const rod = this.rods[i];
    const along = new THREE.Vector3().subVectors(to, from);
    const length = Math.max(along.length(), 1e-6);
    rod.position.copy(from).addScaledVector(along, 0.5);
    rod.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), along.divideScalar(length));
    rod.scale.set(this.radius * thick, length, this.radius * thick);
    rod.material.color.copy(colour);
  }
}

const rodGeometry = new THREE.CylinderGeometry(1, 1, 1, 8, 1, true);

/// A pair's similarity at a glance: red at 0.5 and below, through amber, to
/// green at 1 (matched pairs mostly lie above 0.5, where a 0..1 ramp would
/// paint them all green).
export function similarityColour(s) {
  const t = THREE.MathUtils.clamp((s - 0.5) / 0.5, 0, 1);
  return new THREE.Color().setHSL((t * 120) / 360, 0.75, 0.45);
}

