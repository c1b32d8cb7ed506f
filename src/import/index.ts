export * from './fbxCheck.ts';
export * from './importFile.ts';
export * from './importBatch.ts';
export * from './label.ts';
export * from './waveScale.ts';
export * from './flags.ts';
export * from './nearCopies.ts';
export * from './augment.ts';
