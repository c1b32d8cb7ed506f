export * from './boneNames.ts';
export * from './MixamoBinding.ts';
export * from './mannequin.ts';
export * from './poseClip.ts';
export * from './breathingIdle.ts';
export * from './gestureLayer.ts';
export * from './fingerAim.ts';
