export * from './manifest.ts';
export * from './sessions.ts';
export * from './pool.ts';
export * from './batchPortrayer.ts';
export * from './fitStyle.ts';
export type { StyleEntry, StyleListing } from './styles.ts';
export * from './defaultModels.ts';
export { BODY_RADIUS_M, TURN_EASE_S, TURN_RATE_DEG_S, TURN_THRESHOLD_DEG } from './turning.ts';
