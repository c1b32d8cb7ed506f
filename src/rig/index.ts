export * as quat from './quat.ts';
export * from './rig.ts';
export * from './fk.ts';
export * from './codec.ts';
export * from './objective.ts';
export * from './description.ts';
export * from './cues.ts';
