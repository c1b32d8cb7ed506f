export * from './sequence.ts';
export * from './savgol.ts';
export * from './metrics.ts';
export * from './swings.ts';
export * from './penetration.ts';
export * from './handClearance.ts';
