/**
 * The one rule for a point's target on the character's own body, for the library and the CLI:
 * within BODY_MARGIN_M of the torso or the head, taken as the penetration metrics take them (the
 * hips-to-collars axis and the head's capsule, at rest), whatever way the call turns.
 */
import { HEAD_RADIUS_M } from '../metrics/handClearance.ts';
import { TORSO_RADIUS_M, segmentDistance } from '../metrics/penetration.ts';
import { fkRig } from './fk.ts';
import type { Rig } from './rig.ts';

/** How far off the torso's and the head's capsules a target must be. */
export const BODY_MARGIN_M = 0.05;

interface BodyAtRest {
  hips: number[];
  neck: number[];
  head: number[];
  top: number[];
}

const atRest = new WeakMap<Rig, BodyAtRest>();

function bodyAtRest(rig: Rig): BodyAtRest {
  let body = atRest.get(rig);
  if (!body) {
    const rest = fkRig(rig, rig.neutral).positions;
    const at = (name: string) => [0, 1, 2].map((c) => rest[rig.index(name) * 3 + c]);
    const collars = [at('LeftShoulder'), at('RightShoulder')];
    body = {
      hips: at('Hips'),
      neck: [0, 1, 2].map((c) => (collars[0][c] + collars[1][c]) / 2),
      head: at('Head'),
      top: at('HeadTop_End'),
    };
    atRest.set(rig, body);
  }
  return body;
}

/** Why `target` (root frame, metres from the hips) is on the body, or null where it is not. */
export function bodyTargetProblem(rig: Rig, target: ArrayLike<number>): string | null {
  const b = bodyAtRest(rig);
  const p = [target[0], target[1], target[2]];
  const torso = segmentDistance(b.hips, b.neck, p, p) - TORSO_RADIUS_M;
  const head = segmentDistance(b.head, b.top, p, p) - HEAD_RADIUS_M;
  if (torso < BODY_MARGIN_M || head < BODY_MARGIN_M)
    return (
      `the target [${p.map((v) => v.toFixed(2)).join(', ')}] is on the character's own ` +
      `${torso < head ? 'torso' : 'head'} (within ${100 * BODY_MARGIN_M} cm of it); point at something off the body`
    );
  return null;
}
