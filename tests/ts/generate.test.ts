/** `rlanimate generate`: a gesture as a clip, as GLB (GLTFLoader reads it back) or as BVH (BVHLoader). */
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { AnimationMixer, LoopOnce, Vector3 } from 'three';
import { BVHLoader } from 'three/examples/jsm/loaders/BVHLoader.js';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { describe, expect, it } from 'vitest';
import { portrayBatch } from '../../src/agent/batchPortrayer.ts';
import { directoryReader } from '../../src/agent/nodeReader.ts';
import { loadModels } from '../../src/agent/sessions.ts';
import { clipPoses } from '../../src/data/clip.ts';
import { matchSkeleton, sampleAnimation } from '../../src/import/retarget.ts';
import { canonicalRig as rig, fkRig } from '../../src/rig/index.ts';
import { cli } from '../support/cliRun.ts';
import { expectClose, repoRoot } from '../support/helpers.ts';

const dir = mkdtempSync(join(tmpdir(), 'rlanimate-gen-'));
const modelsDir = join(repoRoot, 'tests/fixtures/agent-tiny');
const generate = (...args: string[]) => cli('generate', '--models', modelsDir, ...args);

describe('rlanimate generate', () => {
  it('writes a clip and the same gesture as BVH; BVHLoader reads it back to the same joint positions', async () => {
    const args = ['--type', 'point', '--target=0.8,0.4,1.5', '--frames', '20'];
    expect((await generate(...args, '--out', join(dir, 'p.json'))).status).toBe(0);
    expect((await generate(...args, '--out', join(dir, 'p.bvh'))).status).toBe(0);
    const poses = clipPoses(rig, JSON.parse(readFileSync(join(dir, 'p.json'), 'utf8')));
    expect(poses).toHaveLength(20);
    const bvh = new BVHLoader().parse(readFileSync(join(dir, 'p.bvh'), 'utf8'));
    expect(bvh.clip.tracks.length).toBeGreaterThan(60);
    const root = bvh.skeleton.bones[0];
    const mixer = new AnimationMixer(root);
    const action = mixer.clipAction(bvh.clip).setLoop(LoopOnce, 1);
    action.clampWhenFinished = true;
    action.play();
    for (const frame of [0, 10, 19]) {
      mixer.setTime(frame / rig.fps);
      root.updateMatrixWorld(true);
      const fk = fkRig(rig, poses[frame]).positions;
      for (const name of ['LeftHand', 'LeftHandIndex1', 'RightHand', 'Head']) {
        const bone = bvh.skeleton.bones.find((b) => b.name === name)!;
        const p = bone.getWorldPosition(new Vector3()).multiplyScalar(0.01); // centimetres
        const j = rig.index(name) * 3;
        expect(
          p.distanceTo(new Vector3(fk[j], fk[j + 1] + rig.rootHeight, fk[j + 2])),
          `${name} @${frame}`,
        ).toBeLessThan(2e-3);
      }
    }
  });
  it('writes GLB that GLTFLoader reads back: the mannequin, its skin and the animation', async () => {
    const args = ['--type', 'wave', '--arm', 'right', '--exaggeration', '0.7', '--frames', '24'];
    expect((await generate(...args, '--out', join(dir, 'w.json'))).status).toBe(0);
    const r = await generate(...args, '--out', join(dir, 'w.glb'));
    expect(r.status, r.stderr).toBe(0);
    const bytes = readFileSync(join(dir, 'w.glb'));
    const gltf = await new GLTFLoader().parseAsync(
      bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength),
      '',
    );
    expect(gltf.animations).toHaveLength(1);
    let skinned = 0;
    gltf.scene.traverse(
      (o) => (skinned += (o as { isSkinnedMesh?: boolean }).isSkinnedMesh ? 1 : 0),
    );
    expect(skinned).toBe(1);
    // Played back, the bones make the generated poses: the binding in reverse (the importer).
    const poses = clipPoses(rig, JSON.parse(readFileSync(join(dir, 'w.json'), 'utf8')));
    const match = matchSkeleton(rig, gltf.scene);
    const frames = sampleAnimation(rig, gltf.scene, match, gltf.animations[0]);
    expect(frames).toHaveLength(24);
    for (const t of [0, 12, 23]) {
      const a = fkRig(rig, poses[t]).positions.slice(),
        b = fkRig(rig, frames[t]).positions;
      for (const name of ['RightHand', 'RightHandIndex1', 'LeftHand', 'Head']) {
        const j = rig.index(name) * 3;
        expect(
          Math.hypot(a[j] - b[j], a[j + 1] - b[j + 1], a[j + 2] - b[j + 2]),
          `${name} @${t}`,
        ).toBeLessThan(2e-3);
      }
    }
  });
  it('portrays from the rest pose in the named style, the type’s default without --style', async () => {
    const args = ['--type', 'point', '--target=0.8,0.4,1.5', '--frames', '12'];
    const run = async (...more: string[]) => {
      const out = join(dir, `s${more.join('')}.json`);
      const r = await generate(...args, ...more, '--out', out);
      expect(r.status, r.stderr).toBe(0);
      return {
        printed: JSON.parse(r.stdout),
        poses: clipPoses(rig, JSON.parse(readFileSync(out, 'utf8'))),
      };
    };
    const byDefault = await run();
    const named = await run('--style', 'tiny-point-b');
    expect(byDefault.printed.style).toBe('tiny-point-a');
    expect(named.printed.style).toBe('tiny-point-b');
    const models = await loadModels(directoryReader(modelsDir), rig);
    const style = (name: string) => models.manifest.styles.find((s) => s.name === name)!.vector;
    const gesture = { type: 'point' as const, target: [0.8, 0.4, 1.5], arm: 'left' as const };
    for (const [got, name] of [
      [byDefault, 'tiny-point-a'],
      [named, 'tiny-point-b'],
    ] as const) {
      const [want] = await portrayBatch(models, rig, [{ gesture, frames: 12, style: style(name) }]);
      got.poses.forEach((pose, t) => expectClose(pose, want.poses[t], 2e-7, `${name} @${t}`));
    }
    expect(
      Math.max(...byDefault.poses[6].map((v, k) => Math.abs(v - named.poses[6][k]))),
    ).toBeGreaterThan(1e-4);
  });
  it.each([
    [['--type', 'point', '--out', join(dir, 'x.json')], /needs --target/],
    [
      [
        '--type',
        'point',
        '--target=0.8,0.4,1.5',
        '--style',
        'jaunty',
        '--out',
        join(dir, 'x.json'),
      ],
      /unknown style 'jaunty'; the styles are tiny-point-a \(point\), tiny-point-b \(point\), tiny-wave \(wave\)/,
    ],
    [
      ['--type', 'wave', '--style', 'tiny-point-a', '--out', join(dir, 'x.json')],
      /style 'tiny-point-a' is a point style, not a wave style/,
    ],
    [
      ['--type', 'wave', '--frames', '1', '--out', join(dir, 'x.json')],
      /--frames must be an integer from 2 to 3000, not 1/,
    ],
    [['--type', 'dance', '--out', join(dir, 'x.json')], /usage/],
    [
      ['--type', 'wave', '--exaggeration', '3', '--out', join(dir, 'x.json')],
      /exaggeration must be a number in \[0, 1\]/,
    ],
    [['--type', 'wave', '--out', join(dir, 'x.fbx')], /write \.json \(a clip\), \.glb/],
    [
      ['--type', 'wave', '--out', join(dir, 'missing', 'w.glb')],
      /--out .*missing\/w\.glb: there is no folder .*missing$/,
    ],
  ])('%j exits 2 with one line naming the problem', async (args, message) => {
    const r = await generate(...(args as string[]));
    expect(r.status).toBe(2);
    expect(r.stderr.trim().split('\n')).toHaveLength(1);
    expect(r.stderr.trim()).toMatch(message);
  });
});
