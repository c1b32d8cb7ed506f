/** The Node-only part of the package (file system access): `import ... from 'rlanimate/node'`. */
export { directoryReader } from './agent/nodeReader.ts';
export { listMotionFiles, readSource } from './import/sourceFiles.ts';
