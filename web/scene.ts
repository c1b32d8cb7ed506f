/** The demo's stage: floor, walls, a few objects to point at, and an invisible backdrop. */
import {
  AmbientLight,
  BackSide,
  BoxGeometry,
  Color,
  DirectionalLight,
  GridHelper,
  HemisphereLight,
  Mesh,
  MeshBasicMaterial,
  MeshStandardMaterial,
  PerspectiveCamera,
  PlaneGeometry,
  Scene,
  SphereGeometry,
  WebGLRenderer,
  type Object3D,
} from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

export interface Stage {
  renderer: WebGLRenderer;
  scene: Scene;
  camera: PerspectiveCamera;
  controls: OrbitControls;
  /** What a click can hit, nearest first; the backdrop catches clicks into empty space. */
  pickable: Object3D[];
  marker: Mesh;
}

export function createStage(canvas: HTMLCanvasElement): Stage {
  const renderer = new WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(Math.min(2, window.devicePixelRatio));
  const scene = new Scene();
  scene.background = new Color(0x262b33);
  const camera = new PerspectiveCamera(50, 1, 0.05, 100);
  camera.position.set(0.6, 1.6, 4.2);
  const controls = new OrbitControls(camera, canvas);
  controls.target.set(0, 1.1, 0);
  controls.update();
  scene.add(new HemisphereLight(0xdfe8ff, 0x30261c, 1.2), new AmbientLight(0xffffff, 0.25));
  const sun = new DirectionalLight(0xffffff, 1.6);
  sun.position.set(2, 4, 3);
  scene.add(sun);

  const pickable: Object3D[] = [];
  const surface = (color: number) => new MeshStandardMaterial({ color, roughness: 0.9 });
  const floor = new Mesh(new PlaneGeometry(12, 12), surface(0x3a4048));
  floor.rotation.x = -Math.PI / 2;
  floor.name = 'floor';
  const back = new Mesh(new PlaneGeometry(12, 5), surface(0x2f353d));
  back.position.set(0, 2.5, -1.2);
  back.name = 'back wall';
  const left = new Mesh(new PlaneGeometry(8, 5), surface(0x333941));
  left.position.set(-4, 2.5, 1);
  left.rotation.y = Math.PI / 2;
  left.name = 'left wall';
  const right = left.clone();
  right.position.x = 4;
  right.rotation.y = -Math.PI / 2;
  right.name = 'right wall';
  scene.add(floor, back, left, right, new GridHelper(12, 24, 0x555d68, 0x444b55));
  pickable.push(floor, back, left, right);
  const objects: [string, Mesh, [number, number, number]][] = [
    ['red box', new Mesh(new BoxGeometry(0.4, 0.4, 0.4), surface(0xb0473f)), [-1.6, 0.2, 1.2]],
    ['lamp', new Mesh(new SphereGeometry(0.15, 24, 16), surface(0xe2c35a)), [0.9, 2.1, 1.0]],
    ['crate', new Mesh(new BoxGeometry(0.6, 0.9, 0.6), surface(0x6c8f5a)), [2.0, 0.45, 1.9]],
  ];
  for (const [name, mesh, p] of objects) {
    mesh.name = name;
    mesh.position.set(...p);
    scene.add(mesh);
    pickable.push(mesh);
  }
  const backdrop = new Mesh(
    new SphereGeometry(20, 16, 12),
    new MeshBasicMaterial({ side: BackSide, visible: false }),
  );
  backdrop.name = 'backdrop';
  scene.add(backdrop);
  pickable.push(backdrop);
  const marker = new Mesh(
    new SphereGeometry(0.05, 16, 12),
    new MeshBasicMaterial({ color: 0x5ad17a }),
  );
  marker.name = 'marker';
  marker.visible = false;
  scene.add(marker);

  const resize = () => {
    const w = canvas.clientWidth || window.innerWidth,
      h = canvas.clientHeight || window.innerHeight;
    renderer.setSize(w, h, false);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
  };
  window.addEventListener('resize', resize);
  resize();
  return { renderer, scene, camera, controls, pickable, marker };
}
