export * from './sequence.ts';
export * from './savgol.ts';
export * from './metrics.ts';
