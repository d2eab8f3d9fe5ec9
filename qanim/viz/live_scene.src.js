// The page side of qanim.viz.live_scene: a qanim.viz.Scene drawn with WebGL (three.js).
//
// The kernel sends the scene once ({kind: "scene"}: every actor's geometry, material and
// pose, the camera, the title and labels) and then only what changed ({kind: "update"}:
// 4×4 matrices, colours, visibility, opacity, moved points). The camera turns here, with no
// kernel round trip; its place is synced to the model once the pointer lets go. A frame is
// drawn (requestAnimationFrame) only when something changed. The messages are numbered; a
// frame that shows a newer one that asks for it acknowledges it (qanim.viz.flow: the player
// sends no frame while two are unacknowledged). The element counts the frames drawn (data-qanim-frames) and
// names the last update shown (data-qanim-update).
//
// Built into live_scene.bundle.js (three.js and its OrbitControls and fat lines, tree-shaken,
// minified; three.js is MIT-licensed, see THREE_LICENSE) from the repository root with
//   npm install --no-save three@0.187.0 esbuild@0.28.2
//   npx esbuild qanim/viz/live_scene.src.js --bundle --minify --format=esm \
//     --legal-comments=none --banner:js="$(cat qanim/viz/live_scene.banner.js)" \
//     --outfile=qanim/viz/live_scene.bundle.js
import {
  BufferAttribute,
  BufferGeometry,
  CanvasTexture,
  Color,
  ColorManagement,
  DirectionalLight,
  DoubleSide,
  FrontSide,
  LinearSRGBColorSpace,
  Mesh,
  MeshPhongMaterial,
  Object3D,
  PerspectiveCamera,
  Points,
  PointsMaterial,
  Scene,
  Vector3,
  WebGLRenderer,
} from "three";
import { OrbitControls } from "three/examples/jsm/controls/OrbitControls.js";
import { LineMaterial } from "three/examples/jsm/lines/LineMaterial.js";
import { LineSegments2 } from "three/examples/jsm/lines/LineSegments2.js";
import { LineSegmentsGeometry } from "three/examples/jsm/lines/LineSegmentsGeometry.js";
import { acknowledger } from "./flow.js";

ColorManagement.enabled = false; // colours and lighting in sRGB values, as VTK computes them

// pyvista's "three lights" (camera lights): [intensity, elevation°, azimuth°].
const LIGHTS = [[1.0, 45, 45], [0.6, -30, -60], [0.5, -30, 60]];

function arrayBuffer(buffer) {
  if (buffer instanceof ArrayBuffer) return buffer;
  return buffer.buffer.slice(buffer.byteOffset, buffer.byteOffset + buffer.byteLength);
}

function floats(buffers, k) {
  return new Float32Array(arrayBuffer(buffers[k]));
}

function segments(points, pairs) {
  const out = new Float32Array(pairs.length * 3);
  for (let i = 0; i < pairs.length; i++) out.set(points.subarray(3 * pairs[i], 3 * pairs[i] + 3), 3 * i);
  return out;
}

let sphereSprite = null;
function sprite() {
  // A lit ball, drawn once: points drawn "as spheres" use it, tinted by their colour.
  if (sphereSprite) return sphereSprite;
  const size = 64, canvas = document.createElement("canvas");
  canvas.width = canvas.height = size;
  const g = canvas.getContext("2d");
  const shade = g.createRadialGradient(size * 0.38, size * 0.36, size * 0.04, size / 2, size / 2, size / 2);
  shade.addColorStop(0, "#ffffff");
  shade.addColorStop(0.35, "#e6e6e6");
  shade.addColorStop(1, "#7a7a7a");
  g.fillStyle = shade;
  g.beginPath();
  g.arc(size / 2, size / 2, size / 2 - 1, 0, 2 * Math.PI);
  g.fill();
  sphereSprite = new CanvasTexture(canvas);
  return sphereSprite;
}

class Actor {
  constructor(spec, buffers, size) {
    this.spec = spec;
    const points = floats(buffers, spec.points);
    if (spec.kind === "triangles") {
      const geometry = new BufferGeometry();
      geometry.setAttribute("position", new BufferAttribute(points, 3));
      geometry.setIndex(new BufferAttribute(new Uint32Array(arrayBuffer(buffers[spec.index])), 1));
      if (spec.normals !== null) geometry.setAttribute("normal", new BufferAttribute(floats(buffers, spec.normals), 3));
      else if (!spec.flat) geometry.computeVertexNormals();
      // VTK's specular term is ks·(n·h)^p; three.js's Blinn–Phong is normalised, larger by
      // about (p/2 + 1)/4, and lit by π·intensity: scaled back to look as in the pictures.
      const ks = spec.specular / (0.5 * (spec.specular_power / 2 + 1));
      this.material = new MeshPhongMaterial({
        side: spec.closed ? FrontSide : DoubleSide,
        flatShading: spec.flat,
        specular: new Color(ks, ks, ks),
        shininess: spec.specular_power,
      });
      this.object = new Mesh(geometry, this.material);
    } else if (spec.kind === "lines") {
      this.pairs = new Uint32Array(arrayBuffer(buffers[spec.index]));
      const geometry = new LineSegmentsGeometry();
      geometry.setPositions(segments(points, this.pairs));
      this.material = new LineMaterial({ linewidth: spec.width });
      this.material.resolution.set(size[0], size[1]);
      this.object = new LineSegments2(geometry, this.material);
    } else {
      const geometry = new BufferGeometry();
      geometry.setAttribute("position", new BufferAttribute(points, 3));
      this.material = new PointsMaterial({
        size: spec.size,
        sizeAttenuation: false,
        map: spec.spheres ? sprite() : null,
        alphaTest: spec.spheres ? 0.5 : 0,
      });
      this.object = new Points(geometry, this.material);
    }
    this.object.frustumCulled = false; // points move in place: no bounding volume to keep
    this.object.matrixAutoUpdate = false;
    this.set(spec);
  }

  set(change) {
    if (change.matrix) this.object.matrix.fromArray(change.matrix);
    if (change.color) this.material.color.set(change.color);
    if (change.opacity !== undefined) {
      this.material.opacity = change.opacity;
      this.material.transparent = change.opacity < 1;
      this.material.depthWrite = change.opacity >= 1;
    }
    if (change.visible !== undefined) this.object.visible = change.visible;
    this.object.matrixWorldNeedsUpdate = true;
  }

  move(points) {
    if (this.spec.kind === "lines") {
      const start = this.object.geometry.attributes.instanceStart.data;
      start.array.set(segments(points, this.pairs));
      start.needsUpdate = true;
    } else {
      const position = this.object.geometry.attributes.position;
      position.array.set(points);
      position.needsUpdate = true;
      if (this.spec.kind === "triangles" && !this.spec.flat) {  // given normals were the first pose's
        this.object.geometry.computeVertexNormals();
      }
    }
  }

  dispose() {
    this.object.geometry.dispose();
    this.material.dispose();
  }
}

let software = null;
function softwareGL() {
  // Whether WebGL runs on the CPU (SwiftShader, llvmpipe: no GPU). There, multisampling
  // costs 2–3× per frame, so edges are left unsmoothed to keep the display rate.
  if (software === null) {
    const gl = document.createElement("canvas").getContext("webgl2");
    const info = gl && gl.getExtension("WEBGL_debug_renderer_info");
    const name = info ? String(gl.getParameter(info.UNMASKED_RENDERER_WEBGL)) : "";
    software = /swiftshader|llvmpipe|software/i.test(name);
    gl?.getExtension("WEBGL_lose_context")?.loseContext();
  }
  return software;
}

// A view of one scene in the element `el`. `onCamera(camera)` is called when the pointer lets
// go of a turned, zoomed or panned view, `onDrawn(number)` after each frame drawn.
export function mount(el, { onCamera = null, onDrawn = null } = {}) {
  el.classList.add("qanim-live-scene");
  el.dataset.qanimFrames = "0";
  el.dataset.qanimUpdate = "0";
  el.style.position = "relative";
  el.style.display = "inline-block";
  el.style.lineHeight = "0";
  const renderer = new WebGLRenderer({ antialias: !softwareGL(), alpha: true });
  renderer.setClearColor(0x000000, 0);
  renderer.outputColorSpace = LinearSRGBColorSpace;
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  const canvas = renderer.domElement;
  canvas.style.display = "block";
  canvas.style.width = canvas.style.height = "100%"; // the element sets the size shown
  canvas.style.cursor = "grab";
  el.append(canvas);
  const overlay = document.createElement("div");
  overlay.style.cssText = "position:absolute;inset:0;pointer-events:none;overflow:hidden;line-height:normal;font-family:Helvetica,Arial,sans-serif";
  const title = document.createElement("div");
  title.style.cssText = "position:absolute;left:6px;top:4px;white-space:pre";
  overlay.append(title);
  el.append(overlay);
  const reset = document.createElement("button");
  reset.type = "button";
  reset.textContent = "⟲";
  reset.title = "reset the view";
  reset.className = "qanim-live-scene-reset";
  reset.style.cssText = "position:absolute;right:6px;top:6px;width:26px;height:26px;padding:0;line-height:24px;font-size:16px;border:1px solid #c7ccd1;border-radius:4px;background:rgba(255,255,255,0.8);color:#333;cursor:pointer";
  el.append(reset);

  const scene = new Scene();
  const camera = new PerspectiveCamera(30, 1.5, 0.01, 100);
  camera.up.set(0, 0, 1);
  scene.add(camera);
  for (const [intensity, elevation, azimuth] of LIGHTS) {
    const light = new DirectionalLight(0xffffff, Math.PI * intensity); // three divides by π
    const theta = (azimuth * Math.PI) / 180, phi = ((90 - elevation) * Math.PI) / 180;
    light.position.set(Math.sin(theta) * Math.sin(phi), Math.cos(phi), Math.cos(theta) * Math.sin(phi));
    light.target = new Object3D();
    camera.add(light, light.target);
  }
  const controls = new OrbitControls(camera, canvas);
  controls.zoomToCursor = false;

  let actors = new Map(), labels = [], home = null, size = [600, 400];
  let frames = 0, shown = 0, applied = 0, wanted = false, turned = false;

  const draw = () => {
    const begin = performance.now();
    wanted = false;
    controls.update();
    renderer.render(scene, camera);
    const p = new Vector3();
    for (const { div, position } of labels) { // placed in % of the view: right at any size shown
      p.set(...position).project(camera);
      div.style.left = `${(p.x + 1) * 50}%`;
      div.style.top = `${(1 - p.y) * 50}%`;
      div.style.transform = "translate(-50%, -100%)";
      div.style.display = p.z < 1 ? "" : "none";
    }
    frames += 1;
    shown = applied;
    el.dataset.qanimFrames = String(frames);
    el.dataset.qanimUpdate = String(shown);
    el.dataset.qanimDrawMs = (performance.now() - begin).toFixed(1);
    if (onDrawn) onDrawn(shown);
  };
  const request = () => {
    if (!wanted) {
      wanted = true;
      requestAnimationFrame(draw);
    }
  };
  const place = (view) => {
    camera.position.set(...view.position);
    controls.target.set(...view.target);
    camera.up.set(...view.up);
    camera.lookAt(controls.target);
    request();
  };
  controls.addEventListener("change", () => {
    turned = true;
    request();
  });
  controls.addEventListener("start", () => (canvas.style.cursor = "grabbing"));
  controls.addEventListener("end", () => {
    canvas.style.cursor = "grab";
    if (turned && onCamera) onCamera(current());
    turned = false;
  });
  const current = () => ({
    position: camera.position.toArray(),
    target: controls.target.toArray(),
    up: camera.up.toArray(),
  });
  reset.addEventListener("click", () => {
    if (home) {
      place(home);
      if (onCamera) onCamera(home);
    }
  });

  const setScene = (spec, number, buffers, view = null) => {
    for (const actor of actors.values()) {
      scene.remove(actor.object);
      actor.dispose();
    }
    actors = new Map();
    size = spec.size;
    // Drawn at the scene's size; shown at it, or narrower (same aspect) in a narrow notebook.
    renderer.setSize(size[0], size[1], false);
    el.style.width = `${size[0]}px`;
    el.style.maxWidth = `min(100%, ${size[0]}px)`;
    el.style.height = "auto";
    el.style.aspectRatio = `${size[0]} / ${size[1]}`;
    // The gradient behind a transparent canvas (cheaper than a textured quad per frame in a
    // software renderer; three.js's blending keeps translucent actors right over it).
    el.style.background = `linear-gradient(${spec.background[0]}, ${spec.background[1]})`;
    for (const item of spec.actors) {
      const actor = new Actor(item, buffers, size);
      actors.set(item.id, actor);
      scene.add(actor.object);
    }
    title.textContent = spec.title ? spec.title.text : "";
    if (spec.title) Object.assign(title.style, { color: spec.title.color, fontSize: `${spec.title.size}px` });
    for (const { div } of labels) div.remove();
    labels = spec.labels.map((label) => {
      const div = document.createElement("div");
      div.textContent = label.text;
      div.style.cssText = `position:absolute;left:0;top:0;color:${label.color};font-size:${label.size}px`;
      overlay.append(div);
      return { div, position: label.position };
    });
    home = spec.camera;
    camera.fov = spec.camera.fov;
    camera.aspect = size[0] / size[1];
    const distance = new Vector3(...home.position).distanceTo(new Vector3(...home.target));
    camera.near = distance / 100;
    camera.far = distance * 100;
    camera.updateProjectionMatrix();
    place(view || home);
    applied = number;
    request();
  };

  const update = (message, buffers) => {
    if (message.matrices.length) {
      const all = floats(buffers, 0);
      message.matrices.forEach((ids, i) => {
        const matrix = all.subarray(16 * i, 16 * i + 16);
        for (const id of ids) actors.get(id)?.set({ matrix });
      });
    }
    for (const [id, change] of message.changes) actors.get(id)?.set(change);
    for (const [id, k] of message.points) actors.get(id)?.move(floats(buffers, k));
    applied = message.number;
    request();
  };

  return {
    setScene,
    update,
    place,
    frames: () => frames,
    dispose: () => {
      controls.dispose();
      for (const actor of actors.values()) actor.dispose();
      renderer.dispose();
      el.replaceChildren();
    },
  };
}

// The anywidget view (qanim.viz.live_scene.LiveScene): asks the kernel for the scene, then
// applies its updates and acknowledges those it drew; the camera, once turned, is kept in
// the model's `camera`.
export function render({ model, el }) {
  const acknowledge = acknowledger((message) => model.send(message));
  let asked = false; // whether the last message received asks for an acknowledgement
  const box = document.createElement("div"); // ipywidgets lays out `el`; the view sizes `box`
  el.append(box);
  const view = mount(box, {
    onCamera: (camera) => {
      model.set("camera", camera);
      model.save_changes();
    },
    onDrawn: (number) => asked && acknowledge(number),
  });
  const receive = (message, buffers) => {
    asked = message?.acknowledge === true;
    if (message?.kind === "scene") {
      const camera = model.get("camera");
      view.setScene(message.scene, message.number, buffers, camera && camera.position ? camera : null);
    } else if (message?.kind === "update") view.update(message, buffers);
  };
  model.on("msg:custom", receive);
  model.send({ kind: "hello" });
  return () => {
    model.off("msg:custom", receive);
    view.dispose();
  };
}

// A static page (Scene.html_page) finds the renderer here.
globalThis.qanimLiveScene = { mount, render };
