export * from './boneNames.ts';
export * from './MixamoBinding.ts';
export * from './mannequin.ts';
