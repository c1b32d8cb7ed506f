/**
 * The probe the demo's browser tests install in the page before its scripts: for every frame the
 * page draws, the bones of each character on screen (world positions), the idle layer's weight and
 * the agent's step and style; and what the tests read from those frames: T-poses, the largest
 * bone moves, the jump at a gesture's start.
 */
/** The bones the probe records per character. */
export const PROBED = [
  'Hips',
  'Spine2',
  'Head',
  'LeftArm',
  'LeftForeArm',
  'LeftHand',
  'RightArm',
  'RightForeArm',
  'RightHand',
  'LeftHandIndex1',
  'LeftHandIndex4',
  'RightHandIndex1',
  'RightHandIndex4',
];

export type P3 = [number, number, number];
export interface ProbedCharacter {
  label: string;
  joints: Record<string, P3>;
  weight: number;
  /** The agent's steps into its gesture, null when idle. */
  step: number | null;
  style: number[] | null;
}
export interface ProbedFrame {
  frame: number;
  /** The display time the page drew the frame at. */
  ms: number;
  ready: boolean;
  loading: boolean;
  marker: P3 | null;
  characters: ProbedCharacter[];
}

/** Runs in the page before its scripts: records every drawn frame (the state a frame leaves is what it drew). */
export function installProbe(bones: string[]): void {
  const w = window as any;
  w.__frames = [];
  let last = -1;
  const watch = () => {
    const demo = w.rlanimateDemo;
    if (demo && demo.frame !== last && w.__frames.length < 20000) {
      last = demo.frame;
      const marker = demo.scene.children.find(
        (o: any) => o.isMesh && o.geometry?.parameters?.radius === 0.05,
      );
      w.__frames.push({
        frame: demo.frame,
        ms: demo.frameMs,
        ready: demo.ready,
        loading: document.getElementById('status')!.classList.contains('loading'),
        marker: marker?.visible ? marker.position.toArray() : null,
        characters: demo.characters
          .filter((c: any) => c.model.parent)
          .map((c: any) => {
            const joints: Record<string, number[]> = {};
            for (const b of c.binding.joints) {
              const name = c.rig.joints[b.joint];
              if (bones.includes(name))
                joints[name] = b.bone.getWorldPosition(b.bone.position.clone()).toArray();
            }
            const agent = demo.agent?.agents[c.agentIndex];
            return {
              label: c.label,
              joints,
              weight: c.layer?.weight ?? 0,
              step: agent?.active ? agent.active.t : null,
              style: agent?.active ? Array.from(agent.condition.slice(0, 8)) : null,
            };
          }),
      });
    }
    requestAnimationFrame(watch);
  };
  requestAnimationFrame(watch);
}

export const sub = (a: P3, b: P3): P3 => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const norm = (a: P3) => Math.hypot(...a);
export const distance = (a: P3, b: P3) => norm(sub(a, b));
export const angleDeg = (a: P3, b: P3) =>
  (Math.acos(
    Math.min(1, Math.max(-1, (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) / (norm(a) * norm(b)))),
  ) *
    180) /
  Math.PI;

/** Both upper arms within 30 degrees of horizontal: the bind pose's T (a gesture raises one). */
export function tPosed(c: ProbedCharacter): boolean {
  return (['Left', 'Right'] as const).every((side) => {
    const d = sub(c.joints[`${side}ForeArm`], c.joints[`${side}Arm`]);
    return Math.abs(d[1]) / norm(d) < 0.5;
  });
}

/** The fingers' bones: the hand shape curls them fast at a gesture's start. */
const FINGER = /Index/;

/**
 * The largest move of any probed bone (or of `bones`) between consecutive entries of one
 * character's frames, and which bone made it.
 */
export function largestMoveOf(seq: ProbedCharacter[], bones?: (name: string) => boolean) {
  let worst = { m: 0, bone: '' };
  for (let k = 1; k < seq.length; k++) {
    const a = seq[k - 1],
      b = seq[k];
    if (a.label !== b.label) continue;
    for (const name of Object.keys(b.joints)) {
      if (!a.joints[name] || (bones && !bones(name))) continue;
      const m = distance(a.joints[name], b.joints[name]);
      if (m > worst.m) worst = { m, bone: name };
    }
  }
  return worst;
}
export const largestMove = (seq: ProbedCharacter[]) => largestMoveOf(seq).m;

/** How fast the idles move a bone, at most (the procedural one under 3 cm/s), m/s. */
export const IDLE_SPEED = 0.05;
/** How far a hand moves in one of the agent's first steps, at most, m. */
const FIRST_STEP_M = 0.01;

/**
 * How far the body's bones (the fingers apart) move beyond what the idle and the agent's first
 * steps move them, from the last idle frame before the gesture that starts after frame `from`
 * to the gesture's first drawn frame (at most maxStepsPerUpdate steps in): a
 * gesture starts from the pose the idle is in.
 */
export function startJump(all: ProbedFrame[], from: number): number {
  const s = all.findIndex((f) => f.frame > from && (f.characters[0]?.step ?? 0) >= 1);
  let p = s - 1;
  while (p > 0 && all[p].characters[0]?.step !== null) p--;
  const jump = largestMoveOf(first(all.slice(p, s + 1)), (n) => !FINGER.test(n));
  const step = all[s].characters[0].step!;
  const gap = (all[s].ms - all[p].ms) / 1000;
  const allowed = IDLE_SPEED * gap + FIRST_STEP_M * step;
  console.log(
    `gesture start: ${(jump.m * 100).toFixed(2)} cm (${jump.bone}) from the idle, at step ${step} after ${(gap * 1000).toFixed(0)} ms, weight ${all[s].characters[0].weight.toFixed(2)}`,
  );
  return jump.m - allowed;
}

/** Each drawn frame's first character. */
export const first = (fs: ProbedFrame[]) =>
  fs.filter((f) => f.characters.length).map((f) => f.characters[0]);

/**
 * A hand over a gesture's frames: the length of its path, and how far it gets from where the
 * gesture found it (a hand left at rest sways with the body, so its path grows but not its reach).
 */
export function handTravel(
  gesture: ProbedCharacter[],
  side: 'Left' | 'Right',
): { path: number; reach: number } {
  const at = (k: number) => gesture[k].joints[`${side}Hand`];
  let path = 0,
    reach = 0;
  for (let k = 1; k < gesture.length; k++) {
    path += distance(at(k), at(k - 1));
    reach = Math.max(reach, distance(at(k), at(0)));
  }
  return { path, reach };
}
