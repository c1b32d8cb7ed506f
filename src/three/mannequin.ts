/**
 * The default character, built in code so the demo needs no download: a skinned mannequin on
 * the Mixamo skeleton (bone names `mixamorig:*`, the canonical rig's proportions), in the spirit
 * of Mixamo's X Bot. Each limb segment is a capsule skinned rigidly to its bone.
 */
import {
  Bone,
  BufferAttribute,
  CapsuleGeometry,
  Group,
  Matrix4,
  MeshStandardMaterial,
  Quaternion,
  Skeleton,
  SkinnedMesh,
  SphereGeometry,
  Vector3,
  type BufferGeometry,
} from 'three';
import { mergeGeometries } from 'three/addons/utils/BufferGeometryUtils.js';
import type { Rig } from '../rig/rig.ts';

const RADIUS: [RegExp, number][] = [
  [/Hand(Thumb|Index|Middle|Ring|Pinky)/, 0.009],
  [/Hand$/, 0.03],
  [/ForeArm/, 0.035],
  [/Arm$/, 0.045],
  [/Shoulder/, 0.045],
  [/UpLeg/, 0.07],
  [/Leg$/, 0.055],
  [/Foot|Toe/, 0.04],
  [/Spine|Hips/, 0.11],
  [/Neck/, 0.045],
];

function radiusOf(name: string): number {
  return RADIUS.find(([re]) => re.test(name))?.[1] ?? 0.04;
}

export interface MannequinOptions {
  color?: number;
  opacity?: number;
  prefix?: string;
}

/** A Group holding the skinned mannequin; its `skeleton` uses Mixamo bone names. */
export function createMannequin(
  rig: Rig,
  options: MannequinOptions = {},
): Group & { skeleton: Skeleton; mesh: SkinnedMesh } {
  const prefix = options.prefix ?? 'mixamorig:';
  const bones = rig.joints.map((name, j) => {
    const b = new Bone();
    b.name = prefix + name;
    b.position.fromArray(rig.offsets, j * 3);
    return b;
  });
  rig.parents.forEach((p, j) => {
    if (p >= 0) bones[p].add(bones[j]);
  });
  bones[0].position.set(0, rig.rootHeight, 0);
  const group = new Group() as Group & { skeleton: Skeleton; mesh: SkinnedMesh };
  group.name = 'RLAnimate mannequin';
  group.add(bones[0]);
  group.updateMatrixWorld(true);

  const parts: BufferGeometry[] = [];
  const world = bones.map((b) => b.getWorldPosition(new Vector3()));
  const add = (geometry: BufferGeometry, joint: number) => {
    const n = geometry.getAttribute('position').count;
    geometry.setAttribute(
      'skinIndex',
      new BufferAttribute(
        new Uint16Array(n * 4).map((_, i) => (i % 4 === 0 ? joint : 0)),
        4,
      ),
    );
    geometry.setAttribute(
      'skinWeight',
      new BufferAttribute(
        new Float32Array(n * 4).map((_, i) => (i % 4 === 0 ? 1 : 0)),
        4,
      ),
    );
    parts.push(geometry);
  };
  rig.parents.forEach((p, j) => {
    if (p < 0) return;
    const name = rig.joints[j];
    if (name.endsWith('Eye') || name === 'HeadTop_End') return;
    const from = world[p],
      to = world[j];
    const length = from.distanceTo(to);
    if (length < 1e-4) return;
    // Legs and the torso hang from the hips; every other segment belongs to its parent bone.
    const owner = rig.joints[p] === 'Hips' && !name.includes('UpLeg') ? j : p;
    const r = radiusOf(rig.joints[owner]);
    const capsule = new CapsuleGeometry(r, Math.max(1e-3, length - r), 4, 10);
    const dir = to.clone().sub(from).normalize();
    const m = new Matrix4().compose(
      from.clone().add(to).multiplyScalar(0.5),
      new Quaternion().setFromUnitVectors(new Vector3(0, 1, 0), dir),
      new Vector3(1, 1, 1),
    );
    capsule.applyMatrix4(m);
    add(capsule, owner);
  });
  const head = rig.index('Head');
  const skull = new SphereGeometry(0.1, 20, 14);
  skull.applyMatrix4(
    new Matrix4().makeTranslation(world[head].x, world[head].y + 0.09, world[head].z + 0.01),
  );
  add(skull, head);
  // Indexed, each part keeping its own smooth normals: a fifth of the vertices of a triangle
  // soup, and capsules shaded round rather than faceted.
  const geometry = mergeGeometries(parts);
  const material = new MeshStandardMaterial({
    color: options.color ?? 0x8a9bb0,
    roughness: 0.55,
    metalness: 0.1,
    transparent: options.opacity !== undefined,
    opacity: options.opacity ?? 1,
  });
  const mesh = new SkinnedMesh(geometry, material);
  mesh.name = 'mannequin';
  const skeleton = new Skeleton(bones);
  mesh.add(bones[0]);
  mesh.bind(skeleton);
  group.add(mesh);
  group.skeleton = skeleton;
  group.mesh = mesh;
  return group;
}
