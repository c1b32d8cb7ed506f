// In Node, from the installed package: the default agent points at a target. Prints how far
// the visible index finger (Index1 to Index4) was from the target at rest and at its closest.
import { AgentPool, canonicalRig as rig, defaultModels, fkRig } from 'rlanimate';

const target = [0.8, 0.4, 1.5];
const pool = await AgentPool.load(defaultModels(), rig);
const agent = pool.agents[0];
const rest = Float64Array.from(agent.pose);
const gesture = agent.point({ target });
const side = gesture.arm === 'left' ? 'Left' : 'Right';
const [base, tip] = ['Index1', 'Index4'].map((n) => rig.index(`${side}Hand${n}`));

function fingerDeg(pose) {
  const p = fkRig(rig, pose).positions;
  const from = (to) => [0, 1, 2].map((k) => to[k] - p[base * 3 + k]);
  const finger = from([p[tip * 3], p[tip * 3 + 1], p[tip * 3 + 2]]);
  const aim = from(target);
  const cos =
    finger.reduce((s, v, k) => s + v * aim[k], 0) / (Math.hypot(...finger) * Math.hypot(...aim));
  return (Math.acos(Math.min(1, Math.max(-1, cos))) * 180) / Math.PI;
}

const restDeg = fingerDeg(rest);
let closestDeg = restDeg;
let steps = 0;
let moved = 0;
while (agent.busy) {
  await pool.step();
  steps++;
  closestDeg = Math.min(closestDeg, fingerDeg(agent.pose));
  for (let k = 0; k < rest.length; k++) moved = Math.max(moved, Math.abs(agent.pose[k] - rest[k]));
}
console.log(
  JSON.stringify({ arm: gesture.arm, fused: pool.fused, steps, restDeg, closestDeg, moved }),
);
