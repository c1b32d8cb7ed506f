export * from './fbxCheck.ts';
export * from './importFile.ts';
export * from './importBatch.ts';
export * from './label.ts';
export * from './augment.ts';
