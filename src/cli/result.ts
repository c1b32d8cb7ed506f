/** A command's printed output and exit code, for commands that can partly fail (exit 1). */
export interface CommandResult {
  output: string;
  code: number;
}

export function isCommandResult(x: unknown): x is CommandResult {
  return typeof x === 'object' && x !== null && 'output' in x && 'code' in x;
}
