/** Property tests: FK keeps bone lengths, the codec round-trips, the metrics behave. */
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import {
  canonicalRig as rig,
  createDescriber,
  createPoseBuffers,
  decodeAction,
  describeLocalPose,
  fkClosure,
  defaultCodec,
  encodeAction,
  fkRig,
} from '../../src/rig/index.ts';
import { normalize } from '../../src/rig/quat.ts';
import { score, smoothness, toSequence } from '../../src/metrics/index.ts';

const codec = defaultCodec(rig);
const J = rig.joints.length;
/** Any pose: every joint at an arbitrary unit quaternion. */
const anyPose = fc
  .array(fc.double({ min: -1, max: 1, noNaN: true }), { minLength: J * 4, maxLength: J * 4 })
  .map((raw) => {
    const local = Float64Array.from(raw);
    for (let j = 0; j < J; j++) {
      if (Math.hypot(...local.subarray(j * 4, j * 4 + 4)) < 1e-3) local[j * 4] = 1;
      normalize(local, j * 4, local, j * 4);
    }
    return local;
  });

describe('properties', () => {
  it('the per-frame describer (FK over 18 joints) equals the full description', () => {
    expect(fkClosure(rig.parents, [...rig.descriptionJoints, ...rig.effectorJoints]).length).toBe(
      18,
    );
    const describe = createDescriber(rig);
    const scratch = createPoseBuffers(J);
    fc.assert(
      fc.property(anyPose, (local) => {
        const got = describe(local, new Float64Array(42), scratch);
        const want = describeLocalPose(rig, local);
        for (let k = 0; k < 42; k++) expect(got[k]).toBe(want[k]);
      }),
    );
  });

  it('FK keeps every bone length', () => {
    fc.assert(
      fc.property(anyPose, (local) => {
        const p = fkRig(rig, local).positions;
        for (let j = 1; j < J; j++) {
          const q = rig.parents[j];
          const len = Math.hypot(
            p[j * 3] - p[q * 3],
            p[j * 3 + 1] - p[q * 3 + 1],
            p[j * 3 + 2] - p[q * 3 + 2],
          );
          const want = Math.hypot(
            rig.offsets[j * 3],
            rig.offsets[j * 3 + 1],
            rig.offsets[j * 3 + 2],
          );
          expect(Math.abs(len - want)).toBeLessThan(1e-9);
        }
      }),
      { numRuns: 60 },
    );
  });

  it('encode(decode(a)) = a', () => {
    fc.assert(
      fc.property(
        fc.array(fc.double({ min: 0, max: 1, noNaN: true }), { minLength: 45, maxLength: 45 }),
        (a) => {
          const back = encodeAction(codec, decodeAction(codec, a));
          for (let i = 0; i < 45; i++) expect(Math.abs(back[i] - a[i])).toBeLessThan(1e-7);
        },
      ),
      { numRuns: 200 },
    );
  });

  const frames = (n: number) =>
    fc.array(
      fc.array(
        fc.array(fc.double({ min: -2, max: 2, noNaN: true }), { minLength: 3, maxLength: 3 }),
        { minLength: 10, maxLength: 10 },
      ),
      {
        minLength: n,
        maxLength: n,
      },
    );

  it('smoothness is unchanged by a constant offset', () => {
    fc.assert(
      fc.property(
        frames(12),
        fc.array(fc.double({ min: -5, max: 5, noNaN: true }), { minLength: 3, maxLength: 3 }),
        (x, offset) => {
          const ref = x.map((f) => f.map((j) => j.map((v) => v + 1)));
          const gen = ref.map((f, t) =>
            f.map((j, k) => j.map((v, c) => v + 0.01 * Math.sin(t * 7 + k * 3 + c))),
          );
          const moved = gen.map((f) => f.map((j) => j.map((v, c) => v + offset[c])));
          const a = smoothness(toSequence(gen, 'gen'), toSequence(ref, 'ref'));
          const b = smoothness(toSequence(moved, 'gen'), toSequence(ref, 'ref'));
          expect(Math.abs(a - b)).toBeLessThan(1e-6);
        },
      ),
      { numRuns: 40 },
    );
  });

  it('score falls as error grows', () => {
    fc.assert(
      fc.property(
        fc.double({ min: 0, max: 0.2, noNaN: true }),
        fc.double({ min: 0.001, max: 0.2, noNaN: true }),
        (e, de) => {
          const ref = Array.from({ length: 5 }, () => Array.from({ length: 10 }, () => [1, 1, 1]));
          const shift = (d: number) =>
            toSequence(
              ref.map((f) => f.map((j) => j.map((v) => v + d))),
              'gen',
            );
          const r = toSequence(ref, 'ref');
          expect(score(shift(e + de), r)).toBeLessThan(score(shift(e), r));
        },
      ),
      { numRuns: 60 },
    );
  });
});
