import { createHash } from 'node:crypto';
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { canonicalRig as rig, checkRanges, rigHashInput } from '../../src/rig/index.ts';
import { ACTION_JOINT_COUNT, ACTION_SIZE, defaultCodec } from '../../src/rig/codec.ts';
import {
  DESCRIPTION_EFFECTORS,
  DESCRIPTION_JOINTS,
  DESCRIPTION_SIZE,
  descriptionPositionOffset,
} from '../../src/rig/description.ts';
import { OBJECTIVE_SIZE } from '../../src/rig/objective.ts';
import { repoRoot } from '../support/helpers.ts';

describe('canonical rig', () => {
  it("carries the sha256 that rig.py computes over the file's text", () => {
    const text = readFileSync(`${repoRoot}/rig/canonical-rig.json`, 'utf8');
    expect(createHash('sha256').update(rigHashInput(text)).digest('hex')).toBe(rig.sha256);
  });
  it('has the joints docs/contract.md, "The rig", lists, in its order, parents first', () => {
    const contract = readFileSync(`${repoRoot}/docs/contract.md`, 'utf8');
    const section = contract.slice(contract.indexOf('## 1. The rig'), contract.indexOf('## 2.'));
    // "`actionJoints` (15): Spine, ..., and per side Shoulder, ...": the names the page lists.
    const listed = (key: string) => {
      const text = section.slice(section.indexOf(`\`${key}\``)).split('\n- ')[0];
      const names = (s: string) =>
        s
          .split(/,|\band\b/)
          .map((n) => n.replace(/\([^)]*\)|[.\s]/g, ''))
          .filter(Boolean);
      const [shared, perSide = ''] = text
        .slice(text.indexOf(':') + 1)
        .split(/per side(?: \(left, then right\))?/);
      const sides = names(perSide);
      return [...names(shared), ...['Left', 'Right'].flatMap((s) => sides.map((n) => s + n))];
    };
    const named = (joints: ArrayLike<number>) => Array.from(joints, (j) => rig.joints[j]);
    expect(named(rig.actionJoints)).toEqual(listed('actionJoints'));
    expect(named(rig.descriptionJoints)).toEqual(listed('descriptionJoints'));
    expect(section).toContain(`${rig.joints.length} joints`);
    expect(rig.parents.every((p, j) => p < j)).toBe(true);
    expect(rig.joints.every((n) => !n.includes(':') && !n.startsWith('mixamorig'))).toBe(true);
  });
  it('rejects ranges the log map cannot cover, naming the joint', () => {
    const wide = Float64Array.from(rig.defaultRanges);
    wide[0] = -Math.PI;
    wide[1] = Math.PI;
    expect(() => checkRanges(wide)).toThrow(/joint 0 reach past pi/);
    expect(() => checkRanges([0, 1, 0, Number.NaN, 0, 1])).toThrow(/finite/);
    expect(() => checkRanges([1, 0, 0, 1, 0, 1])).toThrow(/hi <= lo/);
  });
  it('unknown joint names are a clear error', () =>
    expect(() => rig.index('LeftWing')).toThrow(/no joint named 'LeftWing'/));

  it("sizes the objective, description and action as the rig and training's sizes.py do", () => {
    const py = readFileSync(`${repoRoot}/training/rlanimate/sizes.py`, 'utf8');
    const pySize = (name: string) => Number(new RegExp(`^${name} = (\\d+)`, 'm').exec(py)?.[1]);
    expect([OBJECTIVE_SIZE, DESCRIPTION_SIZE, ACTION_SIZE]).toEqual(
      ['OBJECTIVE_SIZE', 'DESCRIPTION_SIZE', 'ACTION_SIZE'].map(pySize),
    );
    expect(DESCRIPTION_EFFECTORS).toBe(rig.effectorJoints.length);
    expect(DESCRIPTION_JOINTS).toBe(rig.descriptionJoints.length);
    expect(ACTION_JOINT_COUNT).toBe(defaultCodec(rig).joints.length);
    expect(ACTION_SIZE).toBe(defaultCodec(rig).size);
    const last = rig.joints[rig.descriptionJoints[DESCRIPTION_JOINTS - 1]];
    expect(descriptionPositionOffset(rig, last)).toBe(DESCRIPTION_SIZE - 3);
    expect(() => descriptionPositionOffset(rig, 'LeftHandIndex4')).toThrow(/not one of/);
  });
});
