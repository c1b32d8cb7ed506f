/**
 * The package's tools for building and measuring agents (`import ... from 'rlanimate/tools'`):
 * the encodings the models read and write, agent.json's checks, the metrics, the clip format,
 * the procedural dataset, exporters, and the importer's parts (labels, flags, near-copies,
 * augmentation). What a page embedding an agent needs is 'rlanimate' (src/index.ts).
 */

// The rig's math and the encodings (docs/contract.md, "The rig" and "Encodings").
export * as quat from './rig/quat.ts';
export { rigHashInput } from './rig/rig.ts';
export { fk, fkClosure, fkJoints } from './rig/fk.ts';
export * from './rig/codec.ts';
export {
  OBJECTIVE_SIZE,
  gestureHead,
  objectiveAt,
  objectiveSequence,
  pointDirection,
  shoulderRestPosition,
} from './rig/objective.ts';
export * from './rig/cues.ts';
export * from './rig/description.ts';

// agent.json (docs/contract.md, "agent.json").
export {
  FORMAT_VERSION,
  MODEL_NAMES,
  checkManifest,
  defaultFrames,
  manifestCodec,
  stepParts,
  tensorSizes,
  type ConditionPartName,
  type ModelEntry,
  type ModelName,
  type StepEntry,
  type TensorSpec,
} from './agent/manifest.ts';

// The metrics (docs/contract.md, "Metrics"), over positions from clips or descriptions.
export * from './metrics/index.ts';
export { clipPositions, positionsFromDescriptions } from './data/clipPositions.ts';

// Clips, the procedural dataset, and writing poses out.
export {
  CLIP_FORMAT,
  CLIP_VERSION,
  MAX_FRAMES,
  clipFingertips,
  makeClip,
  type ExaggerationScale,
} from './data/clip.ts';
export { proceduralDataset } from './data/dataset.ts';
export { gestureToGlb } from './export/gltf.ts';
export { toBvh } from './export/bvh.ts';

// The importer's parts (docs/contract.md, "Clips"); importFile itself is 'rlanimate'.
export { checkBinaryFbx, fbxVersion, sniffFormat, type FileKind } from './import/fbxCheck.ts';
export {
  IMPORTER_VERSION,
  MIN_FRAMES,
  sha256Hex,
  styleFromPath,
  typeFromFolder,
} from './import/importFile.ts';
export * from './import/importBatch.ts';
export * from './import/label.ts';
export * from './import/waveScale.ts';
export * from './import/flags.ts';
export * from './import/nearCopies.ts';
export * from './import/augment.ts';
