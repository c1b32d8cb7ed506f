/** A cut-off or malformed GLB is named with its problem, before GLTFLoader's "Invalid typed array length". */
import { describe, expect, it } from 'vitest';
import { gestureToGlb } from '../../src/export/gltf.ts';
import { canonicalRig as rig } from '../../src/rig/index.ts';
import { glbProblem } from '../../src/three/glbContainer.ts';
import { parseCharacter } from '../../web/characters.ts';

/** A real GLB: the mannequin, skinned, with a two-frame animation. */
const glb = async () =>
  new Uint8Array(await gestureToGlb(rig, [rig.neutral, rig.neutral], 'still'));
const copy = (bytes: Uint8Array) => bytes.slice().buffer;

describe('the GLB container check', () => {
  it('passes a whole GLB, and anything that is not one (the loader speaks for those)', async () => {
    expect(glbProblem(await glb())).toBeNull();
    expect(glbProblem(new TextEncoder().encode('Kaydara FBX Binary'))).toBeNull();
  });
  it.each([
    [
      'cut in half',
      (b: Uint8Array) => b.subarray(0, b.length >> 1),
      /cut off: \d+ bytes of the \d+ its header declares/,
    ],
    [
      'cut inside its header',
      (b: Uint8Array) => b.subarray(0, 10),
      /cut off: 10 bytes, shorter than a GLB header/,
    ],
    [
      'a chunk longer than the file',
      (b: Uint8Array) => {
        const c = b.slice();
        new DataView(c.buffer).setUint32(12, b.length, true); // the JSON chunk's length
        return c;
      },
      /chunk 0 runs to byte \d+, past the file's \d+/,
    ],
    [
      'version 1',
      (b: Uint8Array) => {
        const c = b.slice();
        new DataView(c.buffer).setUint32(4, 1, true);
        return c;
      },
      /GLB version 1; only version 2/,
    ],
  ])('names a GLB %s', async (_name, edit, message) => {
    expect(glbProblem(edit(await glb()))).toMatch(message);
  });
  it("is what the demo's character loader says, with the file's name", async () => {
    const whole = await glb();
    await expect(parseCharacter(copy(whole), 'mannequin.glb')).resolves.toBeTruthy();
    await expect(parseCharacter(copy(whole.subarray(0, 4096)), 'xbot.glb')).rejects.toThrow(
      /^xbot\.glb could not be read as a character: it is cut off: 4096 bytes of the \d+/,
    );
  });
});
