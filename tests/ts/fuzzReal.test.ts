/**
 * `rlanimate fuzz` over each format of the shared Mixamo files: a binary FBX clip, a GLB clip, a
 * character GLB with several animations, and an ASCII FBX where the folder has one (it has
 * none today: the test says so). Every mutated copy must import or be rejected with one clear
 * line naming the file (src/import/fuzz.ts, unclearBecause), and none may take over 5 s. The
 * suite runs RLANIMATE_FUZZ_CASES cases a file (100 by default: about 13 s on two cores);
 * scripts/fuzz_shared.sh runs the full 300 (about 40 s).
 */
import { closeSync, openSync, readSync } from 'node:fs';
import { join } from 'node:path';
import { expect, it } from 'vitest';
import { sniffFormat } from '../../src/import/fbxCheck.ts';
import { unclearBecause } from '../../src/import/fuzz.ts';
import { listMotionFiles } from '../../src/import/sourceFiles.ts';
import { cli } from '../support/cliRun.ts';
import { clipsMissing, fileMissing, haveShared, mixamo } from '../support/mixamoData.ts';
import { describeNeeding, itNeeding } from '../support/skips.ts';

const CASES = Number(process.env.RLANIMATE_FUZZ_CASES ?? 100);
/** The shared files fuzzed, one of each kind (scripts/fuzz_shared.sh lists the same). */
const FUZZED = [
  'point/pointing-b3654212.fbx',
  'wave/waving-55e2743c.glb',
  'characters/xbot-002f8d26.glb',
];

function kindOf(path: string): string {
  const head = new Uint8Array(64);
  const fd = openSync(path, 'r');
  try {
    return sniffFormat(head.subarray(0, readSync(fd, head, 0, 64, 0)));
  } finally {
    closeSync(fd);
  }
}

/** The first ASCII FBX among the shared files, or null. */
function asciiFbx(): string | null {
  if (!haveShared) return null;
  return (
    listMotionFiles([mixamo]).find((f) => /\.fbx$/i.test(f) && kindOf(f) === 'fbx-ascii') ?? null
  );
}

const ascii = asciiFbx();
if (haveShared && !ascii) console.warn(`fuzz: no ASCII FBX among ${mixamo}; none is fuzzed`);
const files = [...FUZZED.map((f) => join(mixamo, f)), ...(ascii ? [ascii] : [])];

describeNeeding(clipsMissing, `rlanimate fuzz, ${CASES} cases on each shared format`, () => {
  it.each(files)(
    '%s: every case imported or clearly rejected, none over 5 s',
    async (file) => {
      const r = await cli('fuzz', file, '--cases', String(CASES), '--seed', '1', '--json');
      expect(r.stderr).toBe('');
      const s = JSON.parse(r.stdout);
      console.log(
        `fuzz ${file} (${kindOf(file)}): ${s.cases} cases, ${s.imported} imported, ${s.rejected} rejected, ${s.unclear.length} unclear, slowest ${s.slowestMs.toFixed(0)} ms`,
      );
      expect(s.unclear).toEqual([]);
      expect(s.overTimeLimit).toEqual([]);
      expect(s.cases).toBe(CASES);
      expect(s.imported + s.rejected).toBe(CASES);
      expect(s.rejected).toBeGreaterThan(0); // the mutations do break the file
      expect(r.status).toBe(0);
    },
    600_000,
  );
});

itNeeding(fileMissing(join(mixamo, FUZZED[0])), 'the fuzz files are of the kinds named', () => {
  expect(FUZZED.map((f) => kindOf(join(mixamo, f)))).toEqual(['fbx-binary', 'glb', 'glb']);
});

it('a rejection is unclear without the file, on two lines, with a stack, a TypeError or undefined', () => {
  const f = 'clips/a.fbx';
  expect(unclearBecause(`${f}: truncated FBX header (12 bytes)`, f)).toBeNull();
  expect(unclearBecause('truncated FBX header (12 bytes)', f)).toMatch(/name the file/);
  expect(unclearBecause(`${f}: bad node\nmore`, f)).toMatch(/one line/);
  expect(unclearBecause(`${f}: x at parse (/src/a.ts:10:5)`, f)).toMatch(/stack/);
  expect(unclearBecause(`${f}: TypeError: Cannot read properties of null`, f)).toMatch(/inside/);
  expect(unclearBecause(`${f}: the joint undefined has no track`, f)).toMatch(/undefined/);
  expect(unclearBecause(`${f}: 12`, f)).toMatch(/no problem/);
});
