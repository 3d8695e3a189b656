/**
 * A baseline of the sampler for before/after figures in one run: `src/` of a git revision,
 * exported under tmp/ (ignored by git) so that the benchmark page can import its lumbra/gpu next
 * to this tree's (same page, same context, same frames).
 */
import { execFileSync } from 'node:child_process';
import { existsSync, mkdirSync } from 'node:fs';
import { fileURLToPath } from 'node:url';

const ROOT = fileURLToPath(new URL('../../', import.meta.url));

/** Exports `src/` of `revision`; returns the URL path of its lumbra/gpu entry and the commit. */
export function exportBaseline(revision: string): { url: string; commit: string } {
  const commit = execFileSync('git', ['rev-parse', '--short', revision], {
    cwd: ROOT,
    encoding: 'utf8',
  }).trim();
  const folder = `tmp/sampling-baseline-${commit}`;
  if (!existsSync(`${ROOT}${folder}/src/gpu/index.ts`)) {
    mkdirSync(`${ROOT}${folder}`, { recursive: true });
    execFileSync('sh', ['-c', `git archive ${commit} src | tar -x -C ${folder}`], { cwd: ROOT });
  }
  return { url: `/${folder}/src/gpu/index.ts`, commit };
}
