/**
 * The smallest use of the library: an existing three.js scene gets a character that points at
 * whatever is clicked and waves now and then. The lines marked "RLAnimate" are all it takes.
 */
import {
  AmbientLight,
  DirectionalLight,
  PerspectiveCamera,
  Raycaster,
  Scene,
  Vector2,
  WebGLRenderer,
} from 'three';
import {
  AgentPool,
  MixamoBinding,
  canonicalRig,
  createMannequin,
  urlReader,
} from '../../src/index.ts';

const canvas = document.getElementById('view') as HTMLCanvasElement;
const renderer = new WebGLRenderer({ canvas, antialias: true });
renderer.setSize(innerWidth, innerHeight, false);
const scene = new Scene();
const camera = new PerspectiveCamera(50, innerWidth / innerHeight, 0.1, 50);
camera.position.set(0, 1.4, 3.5);
scene.add(new AmbientLight(0xffffff, 0.6), new DirectionalLight(0xffffff, 1.5));

const character = createMannequin(canonicalRig); // or any Mixamo character loaded with GLTFLoader/FBXLoader
scene.add(character);

const pool = await AgentPool.load(urlReader('../models/'), canonicalRig, { aimCorrection: true }); // RLAnimate
const binding = new MixamoBinding(canonicalRig, character); // RLAnimate
const agent = pool.agents[0];

const ray = new Raycaster();
canvas.addEventListener('click', (e) => {
  ray.setFromCamera(
    new Vector2((e.clientX / innerWidth) * 2 - 1, -(e.clientY / innerHeight) * 2 + 1),
    camera,
  );
  const p = ray.ray.at(3, ray.ray.origin.clone());
  // The agent's frame: metres from the hips, +Z ahead of the character.
  try {
    agent.point({ target: [p.x, p.y - canonicalRig.rootHeight, p.z] }); // RLAnimate
  } catch (err) {
    console.warn((err as Error).message); // a target behind the character or at its shoulder
  }
});
// For automation: what the agent is doing.
(window as unknown as { rlanimateEmbed: unknown }).rlanimateEmbed = { agent, binding };
agent.wave({ arm: 'right', exaggeration: 0.6 }); // RLAnimate

let last = performance.now();
renderer.setAnimationLoop((now) => {
  // The agent steps at 30 Hz whatever the display's rate; the character shows its pose
  // interpolated between steps. update() may be called again before it resolves.
  pool.update(Math.max(0, now - last) / 1000).catch((err) => console.error(err)); // RLAnimate
  last = now;
  binding.update(agent.displayPose); // RLAnimate
  renderer.render(scene, camera);
});
