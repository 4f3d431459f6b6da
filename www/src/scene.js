// The three.js stage: renderer (high-DPI, resized with its container), z-up camera with OrbitControls, soft
// image-based lighting with one shadow-casting key light, a grid with a shadow catcher, and labelled world axes.
// It renders on demand: `invalidate()` asks for one frame, so an idle page costs nothing.
// Positions may be as large as the package accepts (1e15): everything drawn hangs under `world`, shifted by
// the motion's centre (a floating origin), so that the GPU's single-precision numbers stay small.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { RoomEnvironment } from 'three/addons/environments/RoomEnvironment.js';
import { textSprite } from './sprites.js';
import { clearRect } from './clear-rect.js';

/** At most this many grid cells across, whatever the scale (a 1e6-wide motion once built 2e6 lines). */
const MAX_GRID_DIVISIONS = 60;

/** The smallest 1, 2 or 5 times a power of ten that is at least `value` (> 0). */
export function niceStep(value) {
  const power = 10 ** Math.floor(Math.log10(value));
  return [1, 2, 5, 10].map((m) => m * power).find((step) => step >= value * (1 - 1e-12));
}

/**
 * `host` holds the canvas; `avoid` lists overlay elements (the readout, the legend) that framing keeps the
 * scene clear of.
 */
export function createStage(host, { avoid = [] } = {}) {
  // Transparent canvas over a CSS gradient: a soft vignette behind the scene at no rendering cost.
  const renderer = new THREE.WebGLRenderer({ antialias: true, alpha: true, powerPreference: 'high-performance' });
  renderer.setClearColor(0x000000, 0);
  renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
  renderer.outputColorSpace = THREE.SRGBColorSpace;
  renderer.toneMapping = THREE.NeutralToneMapping;
  renderer.toneMappingExposure = 1.0;
  renderer.shadowMap.enabled = true;
  renderer.shadowMap.type = THREE.PCFShadowMap;
  renderer.domElement.setAttribute('data-testid', 'canvas');
  host.append(renderer.domElement);

  const scene = new THREE.Scene();
  const pmrem = new THREE.PMREMGenerator(renderer);
  scene.environment = pmrem.fromScene(new RoomEnvironment(), 0.04).texture;
  scene.environmentIntensity = 0.55;
  pmrem.dispose();

  const world = new THREE.Group();
  scene.add(world);
  const origin = new THREE.Vector3();

  THREE.Object3D.DEFAULT_UP.set(0, 0, 1);
  const camera = new THREE.PerspectiveCamera(40, 1, 0.05, 2000);
  camera.up.set(0, 0, 1);
  camera.position.set(22, -26, 18);

  const controls = new OrbitControls(camera, renderer.domElement);
  controls.enableDamping = true;
  controls.dampingFactor = 0.12;

  const key = new THREE.DirectionalLight(0xffffff, 2.2);
  key.castShadow = true;
  key.shadow.mapSize.set(2048, 2048);
  key.shadow.bias = -0.0005;
  key.shadow.normalBias = 0.02;
  key.shadow.radius = 3;
  world.add(key, key.target);
  scene.add(new THREE.HemisphereLight(0xcfe3ff, 0x20242c, 0.6));

  // Floor: grid in the xy-plane plus an invisible plane that only receives shadows.
  const floor = new THREE.Group();
  let grid = null;
  const shadowCatcher = new THREE.Mesh(new THREE.PlaneGeometry(1, 1), new THREE.ShadowMaterial({ opacity: 0.28 }));
  shadowCatcher.receiveShadow = true;
  floor.add(shadowCatcher);
  world.add(floor);

  const axes = new THREE.Group();
  world.add(axes);

  let dirty = true;
  const invalidate = () => {
    dirty = true;
  };
  controls.addEventListener('change', invalidate);

  /** Moves the floating origin to `next` without moving the picture: the camera moves with it. */
  function setOrigin(next) {
    const delta = next.clone().sub(origin);
    origin.copy(next);
    world.position.copy(origin).negate();
    camera.position.sub(delta);
    controls.target.sub(delta);
    camera.updateMatrixWorld();
  }

  /** Grid, axes, shadow camera and floor height fitted to the bounding box of the motion. */
  function layout(box) {
    const size = box.getSize(new THREE.Vector3());
    const center = box.getCenter(new THREE.Vector3());
    const span = Math.max(size.x, size.y, size.z, 1);
    setOrigin(center);

    // Grid: cells of 1, 2 or 5 times a power of ten (1 for the presets), on multiples of the cell, covering
    // the footprint with a margin, in the plane just below the motion.
    const extent = Math.max(size.x, size.y) / 2 + span * 0.6;
    const cell = Math.max(1, niceStep((2 * extent) / MAX_GRID_DIVISIONS));
    const half = Math.ceil(extent / cell);
    if (grid) {
      floor.remove(grid);
      grid.dispose();
    }
    grid = new THREE.GridHelper(2 * half * cell, 2 * half, 0x5b6675, 0x2a313b);
    grid.rotation.x = Math.PI / 2;
    grid.material.transparent = true;
    grid.material.opacity = 0.75;
    floor.add(grid);
    shadowCatcher.scale.set(4 * half * cell, 4 * half * cell, 1);
    const z = Math.floor((box.min.z - 0.5) / cell) * cell;
    floor.position.set(Math.round(center.x / cell) * cell, Math.round(center.y / cell) * cell, z);

    // World axes from the origin, a fifth of the scene long, labelled.
    axes.traverse((node) => {
      if (node.isSprite) {
        node.material.map.dispose();
        node.material.dispose();
      } else if (node.isMesh || node.isLine) {
        node.geometry.dispose();
        node.material.dispose();
      }
    });
    axes.clear();
    const length = Math.max(1.5, Math.round(span / 5));
    const colours = [0xe5534b, 0x57ab5a, 0x539bf5];
    ['x', 'y', 'z'].forEach((name, i) => {
      const dir = new THREE.Vector3().setComponent(i, 1);
      const arrow = new THREE.ArrowHelper(dir, new THREE.Vector3(), length, colours[i], length * 0.12, length * 0.06);
      axes.add(arrow);
      const label = textSprite(name, { color: `#${colours[i].toString(16).padStart(6, '0')}`, size: length * 0.16 });
      label.position.copy(dir).multiplyScalar(length * 1.14);
      axes.add(label);
    });

    // Key light from above-front-left, its shadow camera wrapping the motion.
    key.position.copy(center).add(new THREE.Vector3(-0.6, -0.9, 1.6).multiplyScalar(span * 1.5));
    key.target.position.copy(center);
    const cam = key.shadow.camera;
    const r = span * 0.9 + 2;
    cam.left = -r;
    cam.right = r;
    cam.top = r;
    cam.bottom = -r;
    cam.near = 0.1;
    cam.far = span * 6 + 10;
    cam.updateProjectionMatrix();
    invalidate();
  }

  // The view's centre (principal point) sits at the centre of the part no overlay covers, so that the framed
  // motion, and the orbit about it, stay clear of the readout.
  function clearArea(width, height) {
    const view = host.getBoundingClientRect();
    const rects = avoid.map((node) => {
      const r = node.getBoundingClientRect();
      return { x: r.left - view.left, y: r.top - view.top, width: r.width, height: r.height };
    });
    return clearRect(width, height, rects, 8);
  }

  function centreOn(area, width, height) {
    const dx = width / 2 - (area.x + area.width / 2);
    const dy = height / 2 - (area.y + area.height / 2);
    if (Math.abs(dx) < 0.5 && Math.abs(dy) < 0.5) camera.clearViewOffset();
    else camera.setViewOffset(width, height, dx, dy, width, height);
    camera.updateProjectionMatrix();
  }

  let framed = null; // the box last framed, refitted on a resize until the user moves the camera
  controls.addEventListener('start', () => {
    framed = null;
  });

  /** Points the camera at the box from a three-quarter view that fits it in the uncovered part of the view. */
  function frame(box) {
    const width = Math.max(1, host.clientWidth);
    const height = Math.max(1, host.clientHeight);
    const area = clearArea(width, height);
    centreOn(area, width, height);
    const sphere = box.getBoundingSphere(new THREE.Sphere());
    sphere.center.sub(origin);
    // The sphere's angular radius must fit the uncovered area's smaller side, seen from the principal point.
    const tanHalf = Math.tan(THREE.MathUtils.degToRad(camera.fov) / 2) * (Math.min(area.width, area.height) / height);
    const fit = sphere.radius / Math.sin(Math.atan(tanHalf));
    const direction = new THREE.Vector3(0.75, -1.0, 0.62).normalize();
    camera.position.copy(sphere.center).addScaledVector(direction, fit * 1.02);
    camera.near = fit / 200;
    camera.far = fit * 20;
    camera.updateProjectionMatrix();
    controls.target.copy(sphere.center);
    controls.update();
    framed = box.clone();
    invalidate();
  }

  const resizeListeners = [];
  function resize() {
    const width = Math.max(1, host.clientWidth);
    const height = Math.max(1, host.clientHeight);
    renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    renderer.setSize(width, height, true);
    camera.aspect = width / height;
    if (framed) frame(framed);
    else centreOn(clearArea(width, height), width, height);
    for (const listener of resizeListeners) listener(width, height, renderer.getPixelRatio());
    invalidate();
  }
  new ResizeObserver(resize).observe(host);
  // An overlay that grows or shrinks (compare mode, "more") changes the clear area: frame the motion in it again.
  const overlays = new ResizeObserver(() => {
    const width = Math.max(1, host.clientWidth);
    const height = Math.max(1, host.clientHeight);
    if (framed) frame(framed);
    else centreOn(clearArea(width, height), width, height);
    invalidate();
  });
  for (const node of avoid) overlays.observe(node);
  // A change of devicePixelRatio (browser zoom, moving to another screen) does not resize the host.
  const watchRatio = () => {
    matchMedia(`(resolution: ${window.devicePixelRatio}dppx)`).addEventListener('change', () => {
      resize();
      watchRatio();
    }, { once: true });
  };
  watchRatio();
  resize();

  /** Renders if something changed (or the orbit is still gliding); returns whether it drew. */
  function renderIfNeeded() {
    if (controls.update()) dirty = true;
    if (!dirty) return false;
    dirty = false;
    renderer.render(scene, camera);
    return true;
  }

  return {
    renderer,
    scene,
    world,
    camera,
    controls,
    layout,
    frame,
    invalidate,
    renderIfNeeded,
    onResize: (listener) => resizeListeners.push(listener),
  };
}
