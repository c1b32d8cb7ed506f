/** The `rlanimate` command line. */
import { UsageError } from './errors.ts';
import { benchCommand, benchUsage } from './benchCommand.ts';
import { datasetCommand, datasetUsage } from './datasetCommand.ts';
import { evalCommand, evalUsage } from './evalCommand.ts';
import { fkCommand, fkUsage } from './fkCommand.ts';
import { fuzzCommand, fuzzUsage } from './fuzzCommand.ts';
import { generateCommand, generateUsage } from './generateCommand.ts';
import { importCommand, importUsage } from './importCommand.ts';
import { metricsCommand, metricsUsage } from './metricsCommand.ts';
import { probeCommand, probeUsage } from './probeCommand.ts';
import { isCommandResult, type CommandResult } from './result.ts';

const commands: Record<
  string,
  (argv: string[]) => string | CommandResult | Promise<string | CommandResult>
> = {
  metrics: metricsCommand,
  fk: fkCommand,
  dataset: datasetCommand,
  eval: evalCommand,
  probe: probeCommand,
  bench: benchCommand,
  generate: generateCommand,
  import: importCommand,
  fuzz: fuzzCommand,
};

const usage = [
  'usage:',
  `  ${metricsUsage}`,
  `  ${fkUsage}`,
  `  ${datasetUsage}`,
  `  ${evalUsage}`,
  `  ${probeUsage}`,
  `  ${benchUsage}`,
  `  ${generateUsage}`,
  `  ${importUsage}`,
  `  ${fuzzUsage}`,
].join('\n');

/** Where a command's output and its one-line errors go: process.stdout and process.stderr. */
export interface Output {
  write(text: string): unknown;
}

/** Runs one command; returns the exit code. */
export async function run(
  argv: string[],
  out: Output = process.stdout,
  err: Output = process.stderr,
): Promise<number> {
  const [name, ...rest] = argv;
  if (name === undefined || name === '--help' || name === '-h') {
    out.write(usage + '\n');
    return name === undefined ? 2 : 0;
  }
  const command = commands[name];
  if (!command) {
    err.write(`rlanimate: unknown command '${name}'\n${usage}\n`);
    return 2;
  }
  try {
    const result = await command(rest);
    if (isCommandResult(result)) {
      out.write(result.output + '\n');
      return result.code;
    }
    out.write(result + '\n');
    return 0;
  } catch (e) {
    // parseArgs reports unknown or malformed options with ERR_PARSE_ARGS_* codes.
    const code = (e as NodeJS.ErrnoException).code ?? '';
    if (e instanceof UsageError || code.startsWith('ERR_PARSE_ARGS')) {
      err.write(`rlanimate ${name}: ${(e as Error).message.replace(/\s*\n\s*/g, ' ')}\n`);
      return 2;
    }
    throw e;
  }
}
