export * from './manifest.ts';
export * from './sessions.ts';
export * from './pool.ts';
