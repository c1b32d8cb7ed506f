/**
 * The importer on input the project makes itself: file checks, FBX/GLB round trips to canonical
 * clips on GLB files the project writes, labelling, the hips folded into the body, flags and
 * augmentation.
 */
import { describe, expect, it } from 'vitest';
import { proceduralPoint, proceduralWave, drawTarget } from '../../src/data/procedural/generate.ts';
import { clipFingertips, clipPoses, type Clip } from '../../src/data/clip.ts';
import { SeededRandom } from '../../src/data/random.ts';
import { clipPositions } from '../../src/data/clipPositions.ts';
import { gestureToGlb } from '../../src/export/gltf.ts';
import { mirrorClip, reaimClip, rescaleWave } from '../../src/import/augment.ts';
import { ImportError, checkBinaryFbx, sniffFormat } from '../../src/import/fbxCheck.ts';
import { importFile, typeFromFolder } from '../../src/import/importFile.ts';
import { importBatch } from '../../src/import/importBatch.ts';
import { foldHips, rotateLocal } from '../../src/rig/pose.ts';
import { angleBetween } from '../../src/rig/quat.ts';
import { activeRange, labelMotion, oscillation } from '../../src/import/label.ts';
import { apexFrame, fingerErrorDeg, toTipSequence } from '../../src/metrics/index.ts';
import { canonicalRig as rig, type Rig } from '../../src/rig/index.ts';
import { expectWorldOrientationKept } from './foldedHips.ts';

const point = proceduralPoint(rig, 5, 0, 'left', [0.9, 0.7, 1.6]);
const wave = proceduralWave(rig, 5, 1, 'right', 0.6);

async function glbOf(clip: Clip, r: Rig = rig, prefix?: string): Promise<Uint8Array> {
  return new Uint8Array(await gestureToGlb(r, clipPoses(rig, clip), clip.name, { prefix }));
}

/** Max distance (m) between the 10 metric joints of two clips, `offset` frames into `a`. */
function maxJointDistance(a: Clip, b: Clip, offset: number): number {
  const x = clipPositions(rig, a),
    y = clipPositions(rig, b);
  let worst = 0;
  for (let t = 0; t < y.frames; t++)
    for (let k = 0; k < 30; k += 3) {
      const i = (t + offset) * 30 + k,
        j = t * 30 + k;
      worst = Math.max(
        worst,
        Math.hypot(
          x.data[i] - y.data[j],
          x.data[i + 1] - y.data[j + 1],
          x.data[i + 2] - y.data[j + 2],
        ),
      );
    }
  return worst;
}

describe('file checks', () => {
  it.each([
    ['empty', new Uint8Array(0), /the file is empty/],
    ['not FBX or glTF', new TextEncoder().encode('PNG? no: hello'), /not an FBX or glTF file/],
  ])('%s is refused', (_, bytes, message) => expect(() => sniffFormat(bytes)).toThrow(message));
  const header = (version: number, extra = 0) => {
    const b = new Uint8Array(27 + extra);
    b.set(new TextEncoder().encode('Kaydara FBX Binary  \0\x1a\0'));
    new DataView(b.buffer).setUint32(23, version, true);
    return b;
  };
  it('refuses FBX 6 with the version it found', () =>
    expect(() => checkBinaryFbx(header(6100, 400))).toThrow(
      /FBX 6\.1 \(FileVersion 6100\) is too old/,
    ));
  it('refuses a truncated header', () =>
    expect(() => checkBinaryFbx(header(7400).subarray(0, 20))).toThrow(/truncated FBX header/));
  it('refuses node records that point outside the file', () => {
    const b = header(7400, 400);
    new DataView(b.buffer).setUint32(27, 999999, true);
    expect(() => checkBinaryFbx(b)).toThrow(ImportError);
    expect(() => checkBinaryFbx(b)).toThrow(
      /corrupt FBX: the node record at byte 27 ends at byte 999999/,
    );
  });
  it('takes the gesture type from a point/ or wave/ folder', () => {
    expect(typeFromFolder('a/point/x.fbx')).toBe('point');
    expect(typeFromFolder('a/Waving/x.fbx')).toBe('wave');
    expect(typeFromFolder('a/idle/x.fbx')).toBeNull();
  });
});

describe('import round trip on GLB the project writes', () => {
  it('recovers the canonical motion of a procedural point (prefix mixamorig:, trimmed rest)', async () => {
    const imported = await importFile(rig, await glbOf(point), 'point/p.glb');
    const range = activeRange(clipPositions(rig, point))!;
    expect(imported.clip.rotations.length).toBe(range[1] - range[0] + 1);
    expect(maxJointDistance(point, imported.clip, range[0])).toBeLessThan(2e-3);
    expect(imported.clip.label).toMatchObject({ type: 'point', arm: 'left' });
    expect(imported.flags).toEqual([]);
  });
  it('is indifferent to bone prefix and proportions', async () => {
    // Arms 25% longer, spine 10% shorter: the same rotations make other positions there.
    const offsets = Float64Array.from(rig.offsets, (v, i) => {
      const name = rig.joints[Math.floor(i / 3)];
      return v * (/Arm|Hand/.test(name) ? 1.25 : /Spine|Neck/.test(name) ? 0.9 : 1);
    });
    const other = { ...rig, offsets } as Rig;
    const imported = await importFile(rig, await glbOf(wave, other, 'mixamorig6'), 'w.glb', 'wave');
    const range = activeRange(clipPositions(rig, wave))!;
    expect(maxJointDistance(wave, imported.clip, range[0])).toBeLessThan(2e-3);
    expect(imported.info.prefix).toBe('mixamorig6');
    expect(imported.clip.label).toMatchObject({ type: 'wave', arm: 'right' });
  });
  it('labels procedural clips: type, arm and target direction', async () => {
    const rng = new SeededRandom(11);
    const errors: number[] = [];
    for (let k = 0; k < 6; k++) {
      const arm = k % 2 ? 'right' : 'left';
      const clip = proceduralPoint(rig, 11, k, arm, drawTarget(rig, rng, arm));
      const x = clipPositions(rig, clip);
      const tips = clipFingertips(rig, clip);
      const label = labelMotion(x, tips);
      expect([label.motionType, label.arm]).toEqual(['point', arm]);
      // The labelled target lies on the visible finger's ray, and it agrees in direction with
      // the generator's target, which the generator aims the wrist to index base line at (on
      // the canonical hand that line is some 13 degrees off the finger).
      expect(fingerErrorDeg(x, toTipSequence(tips, 'tips'), label.target, arm)).toBeLessThan(0.01);
      if (clip.label.type === 'point')
        errors.push(fingerErrorDeg(x, toTipSequence(tips, 'tips'), clip.label.target, arm));
      const w = proceduralWave(rig, 11, 10 + k, arm, 0.2 + 0.1 * k);
      const wl = labelMotion(clipPositions(rig, w), clipFingertips(rig, w));
      expect([wl.motionType, wl.arm]).toEqual(['wave', arm]);
    }
    expect(Math.max(...errors)).toBeLessThan(20);
  });
  it('rejects a file without animation and a skeleton without arms, and the batch goes on', async () => {
    const still = new Uint8Array(
      await gestureToGlb(rig, clipPoses(rig, point), 'x', { withAnimation: false }),
    );
    const armless = new Uint8Array(
      await gestureToGlb(rig, clipPoses(rig, point), 'x', { prefix: 'robot:' }),
    );
    // Rename the arm bones in the JSON chunk (same length, so the GLB stays valid).
    const text = new TextDecoder('latin1')
      .decode(armless)
      .replaceAll('robot:LeftArm"', 'robot:LeftAxe"');
    const batch = await importBatch(rig, [
      { path: 'still.glb', bytes: still },
      { path: 'armless.glb', bytes: Uint8Array.from(text, (c) => c.charCodeAt(0)) },
      { path: 'ok.glb', bytes: await glbOf(point) },
    ]);
    expect(batch.imported.map((c) => c.clip.name)).toEqual(['ok']);
    expect(batch.rejected).toEqual([
      { file: 'still.glb', reason: 'the file holds no animation' },
      {
        file: 'armless.glb',
        reason: expect.stringMatching(/lacks the bones LeftArm: no arms to import/),
      },
    ]);
  });
});

describe('hips folded into the body', () => {
  it('keeps the world orientation of Spine and both UpLegs, in place or not', () => {
    const rng = new SeededRandom(4);
    const pose = Float64Array.from(rig.neutral);
    for (let j = 0; j < rig.joints.length; j++) {
      const v = [rng.uniform(-0.6, 0.6), rng.uniform(-0.6, 0.6), rng.uniform(-0.6, 0.6)];
      rotateLocal(pose, j, v);
    }
    expect((angleBetween(pose, 0, rig.neutral, 0) * 180) / Math.PI).toBeGreaterThan(10);
    expectWorldOrientationKept(pose);
    const inPlace = Float64Array.from(pose);
    foldHips(rig, inPlace, inPlace);
    const copy = new Float64Array(pose.length);
    foldHips(rig, pose, copy);
    expect(inPlace).toEqual(copy);
  });
});

describe('flags on constructed clips', () => {
  const poses = clipPoses(rig, point);
  const apex = apexFrame(clipPositions(rig, point), 'left');
  const codes = async (frames: Float64Array[], type: 'point' | 'wave') =>
    (
      await importFile(rig, new Uint8Array(await gestureToGlb(rig, frames, 'x')), 'x.glb', type)
    ).flags.map((f) => f.code);
  it('a clean point and wave have none', async () => {
    expect(await codes(poses, 'point')).toEqual([]);
    expect(await codes(clipPoses(rig, wave), 'wave')).toEqual([]);
  });
  it('one point after another is several gestures', async () => {
    expect(await codes([...poses, ...poses], 'point')).toEqual(['several-gestures']);
  });
  it('a wave cut where the hand is up starts mid-gesture', async () => {
    const w = clipPoses(rig, wave);
    const x = clipPositions(rig, wave);
    // The frame where the right wrist is highest.
    let top = 0;
    for (let t = 0; t < x.frames; t++)
      if (x.data[t * 30 + 8 * 3 + 1] > x.data[top * 30 + 8 * 3 + 1]) top = t;
    expect(await codes(w.slice(top), 'wave')).toContain('mid-gesture');
  });
  it('a point held for 4 s runs too long', async () => {
    const held = [...poses.slice(0, apex), ...Array(120).fill(poses[apex]), ...poses.slice(apex)];
    expect(await codes(held, 'point')).toEqual(['too-long']);
  });
});

describe('augmentation', () => {
  it('mirroring twice gives the clip back', () => {
    const twice = mirrorClip(rig, mirrorClip(rig, point, 'm'), 'mm');
    expect(twice.label).toEqual(point.label);
    expect(maxJointDistance(point, twice, 0)).toBeLessThan(1e-6);
  });
  it('re-aims the visible finger within 5 degrees at its own apex frame (median of 40 targets)', () => {
    const rng = new SeededRandom(3);
    const apex = apexFrame(clipPositions(rig, point), 'left');
    const errors: number[] = [];
    const shifts: number[] = [];
    for (let k = 0; k < 40; k++) {
      const target = drawTarget(rig, rng, 'left', {
        azimuth: [-80, 80],
        elevation: [-30, 60],
        distance: [1, 3],
      });
      const { clip } = reaimClip(rig, point, target, 'r');
      const x = clipPositions(rig, clip);
      errors.push(
        fingerErrorDeg(x, toTipSequence(clipFingertips(rig, clip), 'tips'), target, 'left'),
      );
      shifts.push(Math.abs(apexFrame(x, 'left') - apex));
    }
    const median = (xs: number[]) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
    expect(median(errors)).toBeLessThan(5);
    expect(median(shifts)).toBeLessThanOrEqual(1);
  });
  it('re-scaling a wave scales its swing and keeps its length', () => {
    const amp = (c: Clip) => oscillation(clipPositions(rig, c), 'right').amplitudeM;
    const small = rescaleWave(rig, wave, 0.5, 's'),
      big = rescaleWave(rig, wave, 1.5, 'b');
    expect(amp(small)).toBeLessThan(amp(wave));
    expect(amp(big)).toBeGreaterThan(amp(wave));
    expect(maxJointDistance(wave, rescaleWave(rig, wave, 1, 'same'), 0)).toBeLessThan(1e-6);
    expect(big.rotations.length).toBe(wave.rotations.length);
  });
  it("widened 'outward', a wave grows away from the body's midline and keeps its inward swing", () => {
    // The right wrist's x over the clip: the right arm is on -x, so outward is lower x.
    // Over the raised frames (the wrist above the elbow), without the raise and the lowering
    // (their first and last fifth), where the arm passes its widest on the way up and down.
    const wristX = (c: Clip) => {
      const x = clipPositions(rig, c);
      const at = (t: number, j: number, k: number) => x.data[t * 30 + (5 + j) * 3 + k];
      const raised = Array.from({ length: x.frames }, (_, t) => t).filter(
        (t) => at(t, 3, 1) > at(t, 2, 1),
      );
      const cut = Math.floor(raised.length / 5);
      return raised.slice(cut, raised.length - cut).map((t) => at(t, 3, 0));
    };
    const plain = wristX(wave);
    const both = wristX(rescaleWave(rig, wave, 1.6, 'both'));
    const out = wristX(rescaleWave(rig, wave, 1.6, 'out', 'outward'));
    // Inward (the highest x) the outward copy stays within a centimetre of the clip, where
    // widening both ways carries the hand further in.
    expect(Math.abs(Math.max(...out) - Math.max(...plain))).toBeLessThan(0.01);
    expect(Math.max(...both) - Math.max(...plain)).toBeGreaterThan(0.01);
    // Outward it goes as far as widening both ways does.
    expect(Math.min(...plain) - Math.min(...out)).toBeGreaterThan(0.01);
    expect(Math.abs(Math.min(...out) - Math.min(...both))).toBeLessThan(0.01);
    // Narrowed, 'outward' is the same as both ways.
    const a = rescaleWave(rig, wave, 0.6, 'a', 'outward'),
      b = rescaleWave(rig, wave, 0.6, 'b');
    expect(maxJointDistance(a, b, 0)).toBeLessThan(1e-9);
  });
});
