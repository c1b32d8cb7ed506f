// TypeScript 5.0's DOM library predates VideoFrame, which @types/three's VideoFrameTexture names
// as a type (an empty interface merges with the DOM's own where it has one).
// eslint-disable-next-line @typescript-eslint/no-empty-object-type
interface VideoFrame {}
