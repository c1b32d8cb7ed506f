/**
 * Mixamo bone names differ by prefix between files (`mixamorig:Hips`, `mixamorig1Hips`,
 * `mixamorig6:Hips`, plain `Hips`); the canonical rig uses the bare names.
 */
const PREFIX = /^(?:.*[:|])?mixamorig\d*[:_]?|^.*:/i;

export function canonicalBoneName(name: string): string {
  return name.replace(PREFIX, '');
}
