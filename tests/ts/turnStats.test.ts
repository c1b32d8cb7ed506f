/**
 * The turn statistics (public/models/turns.json): derived from the real Mixamo standing turns in
 * ../shared/mixamo/turn, the shipped file is what `rlanimate turns` makes of them; a file that is
 * not a turn, and a turns file that is malformed or for another rig, are refused by name.
 */
import { mkdtempSync, readFileSync, readdirSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { parseTurns, type TurnsFile } from '../../src/agent/turnClips.ts';
import { SHIPPED_TURNS_COMMAND } from '../../src/cli/turnsCommand.ts';
import { run } from '../../src/cli/main.ts';
import { ImportError, breathingIdle, canonicalRig as rig } from '../../src/index.ts';
import { turnStatistics } from '../../src/import/turnStats.ts';
import { gestureToGlb } from '../../src/tools.ts';
import { repoRoot } from '../support/helpers.ts';
import { fileMissing, mixamo } from '../support/mixamoData.ts';
import { describeNeeding } from '../support/skips.ts';

const shippedPath = join(repoRoot, 'public/models/turns.json');
const shipped = (): TurnsFile => JSON.parse(readFileSync(shippedPath, 'utf8'));
const turnDir = join(mixamo, 'turn');

describeNeeding(
  fileMissing(turnDir),
  'turns.json from the real turns (../shared/mixamo/turn)',
  () => {
    it('is what the derivation makes of them, byte for byte', async () => {
      const files = readdirSync(turnDir)
        .filter((f) => /\.fbx$/i.test(f))
        .sort();
      expect(files.length).toBeGreaterThanOrEqual(18);
      const sources = files.map((file) => ({
        file,
        bytes: new Uint8Array(readFileSync(join(turnDir, file))),
      }));
      const derived = await turnStatistics(rig, sources, SHIPPED_TURNS_COMMAND);
      expect(JSON.stringify(derived) + '\n').toBe(readFileSync(shippedPath, 'utf8'));
      // Every clip is classed, and each class is one of its own clips.
      const file = shipped();
      expect(file.provenance.clips.map((c) => c.file)).toEqual(files);
      for (const c of file.classes)
        expect(file.provenance.clips.find((p) => p.file === c.clip)?.class).toBe(c.name);
    }, 120_000);
  },
);

describe('the shipped turns', () => {
  it('hold a left and a right turn of about 90 and 180 degrees, with provenance', () => {
    const file = shipped();
    expect(file.provenance.command).toBe(SHIPPED_TURNS_COMMAND);
    const angles = Object.fromEntries(file.classes.map((c) => [c.name, c.angleDeg]));
    expect(Object.keys(angles).sort()).toEqual(['left-180', 'left-90', 'right-180', 'right-90']);
    expect(angles['left-90']).toBeGreaterThan(80);
    expect(angles['left-180']).toBeGreaterThan(160);
    expect(angles['right-90']).toBeLessThan(-80);
    expect(angles['right-180']).toBeLessThan(-160);
    const set = parseTurns(rig, file);
    // The offsets are the identity at both ends: a turn leaves the stance as it found it.
    const q = new Float64Array(4);
    for (const c of [...set.left, ...set.right])
      for (const u of [0, 1])
        for (let k = 0; k < set.joints.length; k++) {
          c.offsetAt(u, k, q, 0);
          expect(Math.abs(q[0])).toBeGreaterThan(0.9999);
        }
  });

  it.each([
    ['another format', (f: any) => (f.format = 'x'), /not an rlanimate-turns file/],
    ['another rig', (f: any) => (f.rig = 'abc'), /made for the rig abc, not this rig/],
    ['an unknown joint', (f: any) => (f.joints[0] = 'Tail'), /no joint named 'Tail'/],
    [
      'a short yaw curve',
      (f: any) => f.classes[0].yaw.pop(),
      /class "left-180": yaw must be 17 numbers/,
    ],
    [
      'a bad offset',
      (f: any) => (f.classes[1].offsets[2][3] = null),
      /class "left-90": offsets must be/,
    ],
    [
      'no right turn',
      (f: any) => (f.classes = f.classes.filter((c: any) => c.angleDeg > 0)),
      /one right turn/,
    ],
  ])('refuses a turns file with %s, by name', (_n, edit, message) => {
    const f = shipped();
    edit(f);
    expect(() => parseTurns(rig, f)).toThrow(message);
  });
});

describe('rlanimate turns', () => {
  it('refuses a clip that does not turn, naming it, and writes nothing', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'rlanimate-turns-'));
    try {
      const idle = breathingIdle(rig, rig.neutral, { seconds: 1, amplitude: 3 });
      const bytes = new Uint8Array(await gestureToGlb(rig, idle, 'idle'));
      await expect(turnStatistics(rig, [{ file: 'idle.glb', bytes }], 'x')).rejects.toThrow(
        /^idle\.glb: the hips turn -?\d+\.\d degrees: not a standing turn/,
      );
      await expect(turnStatistics(rig, [{ file: 'idle.glb', bytes }], 'x')).rejects.toBeInstanceOf(
        ImportError,
      );
      const err: string[] = [];
      const out = { write: (t: string) => err.push(t) };
      expect(await run(['turns', '--out', join(dir, 'turns.json')], out, out)).toBe(2);
      expect(err.join('')).toMatch(/usage: rlanimate turns --source/);
      expect(readdirSync(dir)).toEqual([]);
    } finally {
      rmSync(dir, { recursive: true, force: true });
    }
  });
});
