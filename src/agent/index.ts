export * from './manifest.ts';
export * from './sessions.ts';
export * from './pool.ts';
export * from './batchPortrayer.ts';
export * from './fitStyle.ts';
export type { StyleEntry } from './styles.ts';
export * from './defaultModels.ts';
