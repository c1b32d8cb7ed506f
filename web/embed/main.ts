/**
 * The smallest use of the library: an existing three.js scene gets a character that idles,
 * points at whatever is clicked and waves at start, each gesture laid over the idle and handed
 * back to it. The lines marked "RLAnimate" are all it takes. Nothing is drawn until the agent has
 * loaded, so the character is never seen in its bind pose.
 */
import {
  AmbientLight,
  AnimationMixer,
  DirectionalLight,
  GridHelper,
  Mesh,
  MeshBasicMaterial,
  MeshStandardMaterial,
  PerspectiveCamera,
  Plane,
  PlaneGeometry,
  Raycaster,
  Scene,
  SphereGeometry,
  Vector2,
  Vector3,
  WebGLRenderer,
  type Ray,
} from 'three';
import {
  AgentPool,
  GestureLayer,
  MixamoBinding,
  breathingIdle,
  canonicalRig,
  createMannequin,
  poseClip,
  urlReader,
  type Gesture,
} from '../../src/index.ts';

const canvas = document.getElementById('view') as HTMLCanvasElement;
const renderer = new WebGLRenderer({ canvas, antialias: true });
renderer.setSize(innerWidth, innerHeight, false);
const scene = new Scene();
const camera = new PerspectiveCamera(50, innerWidth / innerHeight, 0.1, 50);
camera.position.set(0, 1.5, 4.2);
camera.lookAt(0, 1.1, 0); // a little down: the floor in front of the feet shows
scene.add(new AmbientLight(0xffffff, 0.6), new DirectionalLight(0xffffff, 1.5));
const floor = new Mesh(new PlaneGeometry(10, 10), new MeshStandardMaterial({ color: 0x3a4048 }));
floor.rotation.x = -Math.PI / 2;
scene.add(floor, new GridHelper(10, 20, 0x5a6270, 0x474e59));
// Where the last click sent the finger, shown until that point ends.
const marker = new Mesh(new SphereGeometry(0.04), new MeshBasicMaterial({ color: 0xffc940 }));
marker.visible = false;
scene.add(marker);
const note = document.getElementById('note')!;

const character = createMannequin(canonicalRig); // or any Mixamo character loaded with GLTFLoader/FBXLoader
scene.add(character);

const pool = await AgentPool.load(urlReader('../models/'), canonicalRig, { aimCorrection: true }); // RLAnimate
const binding = new MixamoBinding(canonicalRig, character); // RLAnimate
const agent = pool.agents[0];
// Any AnimationMixer clip made for the character works as the idle (a Mixamo idle downloaded
// for it, say); this one breathes around the agent's rest pose.
const mixer = new AnimationMixer(character);
const idle = poseClip(
  binding,
  breathingIdle(canonicalRig, pool.restPose),
  canonicalRig.fps,
  'idle',
); // RLAnimate
mixer.clipAction(idle).play();
// fingerAim: each point finished on the character's own finger (binding.targetToWorld places
// a target in the world, as the character's hips and size put it).
const layer = new GestureLayer(binding, mixer, agent, { fingerAim: binding.targetToWorld }); // RLAnimate
note.textContent = 'Click the floor, or the air in front of the character, to point there.'; // it turns to a spot behind it

// A click lands on the floor, or, above the horizon, on an upright plane 1.5 m in front of the
// character.
const FLOOR = new Plane(new Vector3(0, 1, 0), 0);
const AHEAD = new Plane(new Vector3(0, 0, 1), -1.5);
const landing = (ray: Ray): Vector3 =>
  ray.intersectPlane(FLOOR, new Vector3()) ??
  ray.intersectPlane(AHEAD, new Vector3()) ??
  ray.at(3, new Vector3());

const ray = new Raycaster();
let pointing: Gesture | null = null;
canvas.addEventListener('click', (e) => {
  ray.setFromCamera(
    new Vector2((e.clientX / innerWidth) * 2 - 1, -(e.clientY / innerHeight) * 2 + 1),
    camera,
  );
  const p = landing(ray.ray);
  // The agent's frame: metres from the hips, +Z ahead of the character as it was bound.
  const target = binding.targetFromWorld(p); // RLAnimate
  try {
    // turn: a spot behind the character or far to its side is turned to first.
    pointing = layer.point({ target, turn: true }); // RLAnimate
    marker.position.copy(p);
    marker.visible = true;
    note.textContent = `Pointing at (${target.map((v) => v.toFixed(2)).join(', ')}) m from the hips`;
  } catch (err) {
    marker.visible = false;
    note.textContent = (err as Error).message; // a spot on the character itself, say
  }
});
agent.onEnd((e) => {
  if (e.gesture === pointing) marker.visible = false;
});
// For automation: what the agent is doing.
(window as unknown as { rlanimateEmbed: unknown }).rlanimateEmbed = {
  agent,
  binding,
  layer,
  scene,
  camera,
  marker,
};
layer.wave({ arm: 'right', exaggeration: 0.6 }); // RLAnimate

let last = performance.now();
renderer.setAnimationLoop((now) => {
  const delta = Math.max(0, now - last) / 1000;
  last = now;
  // The agent steps at 30 Hz whatever the display's rate; update() may be called again before
  // it resolves. The layer plays the idle and lays the agent's pose, interpolated between
  // steps, over it.
  pool.update(delta).catch((err) => console.error(err)); // RLAnimate
  layer.update(delta); // RLAnimate
  renderer.render(scene, camera);
});
