/**
 * A gesture as a glTF binary (GLB): the default mannequin (a skinned mesh on the Mixamo
 * skeleton, `mixamorig:` names) with one animation that plays the canonical poses, so any glTF
 * tool (Blender, three.js, model viewers) can use it. Written by three.js's GLTFExporter; each
 * frame's bone rotations come from MixamoBinding, as the character in the demo gets them.
 */
import { AnimationClip, QuaternionKeyframeTrack } from 'three';
import { GLTFExporter } from 'three/addons/exporters/GLTFExporter.js';
import type { Rig } from '../rig/rig.ts';
import { MixamoBinding } from '../three/MixamoBinding.ts';
import { createMannequin } from '../three/mannequin.ts';

/**
 * GLTFExporter reads its Blobs with FileReader, which Node lacks; Blob.arrayBuffer() does the
 * same work. Installed only where FileReader is missing.
 */
function ensureFileReader(): void {
  const g = globalThis as { FileReader?: unknown };
  if (g.FileReader) return;
  g.FileReader = class {
    result: ArrayBuffer | string | null = null;
    onloadend: (() => void) | null = null;
    readAsArrayBuffer(blob: Blob) {
      void blob.arrayBuffer().then((b) => {
        this.result = b;
        this.onloadend?.();
      });
    }
    readAsDataURL(blob: Blob) {
      void blob.arrayBuffer().then((b) => {
        this.result = `data:${blob.type || 'application/octet-stream'};base64,${Buffer.from(b).toString('base64')}`;
        this.onloadend?.();
      });
    }
  };
}

/** GLB bytes of the mannequin playing `frames` (canonical local poses) at the rig's rate. */
export async function gestureToGlb(
  rig: Rig,
  frames: Float64Array[],
  name: string,
  options: { prefix?: string; withAnimation?: boolean } = {},
): Promise<ArrayBuffer> {
  if (frames.length === 0) throw new Error('a gesture needs at least one frame');
  ensureFileReader();
  const mannequin = createMannequin(rig, { prefix: options.prefix });
  const binding = new MixamoBinding(rig, mannequin);
  const times = Float32Array.from(frames, (_, t) => t / rig.fps);
  const values = binding.joints.map(() => new Float32Array(frames.length * 4));
  frames.forEach((pose, t) => {
    binding.update(pose);
    binding.joints.forEach((b, k) => b.bone.quaternion.toArray(values[k], t * 4));
  });
  const tracks = binding.joints.map(
    // By uuid: PropertyBinding cannot parse the colon of `mixamorig:Hips` in a track name.
    (b, k) => new QuaternionKeyframeTrack(`${b.bone.uuid}.quaternion`, times, values[k]),
  );
  // Back to the rest pose, so the file's skeleton binds as it was built.
  binding.update(rig.neutral);
  const clip = new AnimationClip(name, frames.length > 1 ? times[times.length - 1] : 0, tracks);
  const result = await new GLTFExporter().parseAsync(mannequin, {
    binary: true,
    animations: options.withAnimation === false ? [] : [clip],
  });
  return result as ArrayBuffer;
}
