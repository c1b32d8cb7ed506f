export * from './rig/index.ts';
export * from './metrics/index.ts';
