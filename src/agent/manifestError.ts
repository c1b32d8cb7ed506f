/** The error of a model folder the runtime cannot use: its message names the file and the problem. */
export class ManifestError extends Error {
  override name = 'ManifestError';
}
