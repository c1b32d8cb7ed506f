/** A command's printed output and exit code, for commands that can partly fail (exit 1). */
export interface CommandResult {
  output: string;
  code: number;
  /** Lines for stderr beside the output: what was skipped, and why. */
  notes?: string[];
}

export function isCommandResult(x: unknown): x is CommandResult {
  return typeof x === 'object' && x !== null && 'output' in x && 'code' in x;
}
