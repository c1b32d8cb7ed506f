import { createHash } from 'node:crypto';
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { canonicalRig as rig, checkRanges, rigHashInput } from '../../src/rig/index.ts';
import { repoRoot } from './helpers.ts';

describe('canonical rig', () => {
  it("carries the sha256 that rig.py computes over the file's text", () => {
    const text = readFileSync(`${repoRoot}/rig/canonical-rig.json`, 'utf8');
    expect(createHash('sha256').update(rigHashInput(text)).digest('hex')).toBe(rig.sha256);
  });
  it('has the joints of docs/contract.md, "The rig"', () => {
    expect(rig.actionJoints.length).toBe(15);
    expect(rig.descriptionJoints.length).toBe(10);
    expect(rig.effectorJoints.length).toBe(4);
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
});
