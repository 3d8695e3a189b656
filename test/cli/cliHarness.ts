/** Runs the `lumbra` command in-process and captures what it prints. */
import { runCli } from '../../src/cli/runCli.js';

export interface CliResult {
  code: number;
  stdout: string;
  stderr: string;
}

export async function lumbra(args: string[], stdin = ''): Promise<CliResult> {
  let stdout = '';
  let stderr = '';
  const code = await runCli(args, {
    stdout: { write: (t: string) => (stdout += t) },
    stderr: { write: (t: string) => (stderr += t) },
    readStdin: () => stdin,
  });
  return { code, stdout, stderr };
}

/**
 * The NREL SPA worked example's site and conditions as command-line options (Reda & Andreas 2004,
 * Table A5.1: 2003-10-17 12:30:30 local, UTC−7; zenith 50.111622°, azimuth 194.340241°).
 */
export const SPA_WORKED_EXAMPLE_ARGS: readonly string[] = [
  '--time',
  '2003-10-17T12:30:30-07:00',
  '--lat',
  '39.742476',
  '--lon',
  '-105.1786',
  '--elevation',
  '1830.14',
  '--pressure',
  '820',
  '--temperature',
  '11',
  '--delta-t',
  '67',
];
