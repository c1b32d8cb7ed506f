/**
 * Writes a gesture as BVH on the canonical rig: the hierarchy with T-pose offsets in
 * centimetres (the root's at 0: its position channel places it), then per frame the root
 * position and every joint's local rotation as Z X Y
 * Euler angles in degrees (three.js's BVHLoader reads it back).
 */
import { Euler, Quaternion } from 'three';
import type { Rig } from '../rig/rig.ts';

const CM = 100;
const f = (v: number) => (Math.abs(v) < 5e-7 ? '0' : v.toFixed(6));

export function toBvh(rig: Rig, frames: Float64Array[]): string {
  if (frames.length === 0) throw new Error('a BVH needs at least one frame');
  const children = rig.joints.map((_, j) =>
    Array.from(rig.parents).flatMap((p, k) => (p === j ? [k] : [])),
  );
  const lines: string[] = ['HIERARCHY'];
  const order: number[] = [];
  const walk = (j: number, depth: number) => {
    const pad = '  '.repeat(depth);
    const o = [0, 1, 2].map((c) => rig.offsets[j * 3 + c] * CM);
    lines.push(
      `${pad}${j === 0 ? 'ROOT' : 'JOINT'} ${rig.joints[j]}`,
      `${pad}{`,
      `${pad}  OFFSET ${o.map(f).join(' ')}`,
    );
    lines.push(
      `${pad}  CHANNELS ${j === 0 ? '6 Xposition Yposition Zposition ' : '3 '}Zrotation Xrotation Yrotation`,
    );
    order.push(j);
    if (children[j].length === 0)
      lines.push(`${pad}  End Site`, `${pad}  {`, `${pad}    OFFSET 0 0 0`, `${pad}  }`);
    for (const k of children[j]) walk(k, depth + 1);
    lines.push(`${pad}}`);
  };
  walk(0, 0);
  lines.push('MOTION', `Frames: ${frames.length}`, `Frame Time: ${(1 / rig.fps).toFixed(6)}`);
  const q = new Quaternion();
  const e = new Euler();
  const deg = 180 / Math.PI;
  for (const pose of frames) {
    const values: string[] = ['0', f(rig.rootHeight * CM), '0'];
    for (const j of order) {
      q.set(pose[j * 4 + 1], pose[j * 4 + 2], pose[j * 4 + 3], pose[j * 4]);
      e.setFromQuaternion(q, 'ZXY');
      values.push(f(e.z * deg), f(e.x * deg), f(e.y * deg));
    }
    lines.push(values.join(' '));
  }
  return lines.join('\n') + '\n';
}
