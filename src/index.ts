export * from './rig/index.ts';
export * from './metrics/index.ts';
export * from './agent/index.ts';
export * from './three/index.ts';
export * from './data/clip.ts';
export { proceduralDataset } from './data/dataset.ts';
export * from './import/index.ts';
export { gestureToGlb } from './export/gltf.ts';
export { toBvh } from './export/bvh.ts';
