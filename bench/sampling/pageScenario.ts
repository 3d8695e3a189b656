/**
 * What the browser benchmarks share with their pages: calling a page's `window.scenarios[name]`
 * (each bench page registers its scenarios there) with JSON-able arguments, and the shape of a
 * Chromium trace event as Playwright's CDP `Tracing` domain hands them back.
 */
import type { Page } from 'playwright-core';

/** A Chromium trace event (the fields the benches read). */
export interface TraceEvent {
  name: string;
  cat?: string;
  ph: string;
  pid: number;
  tid: number;
  ts: number;
  dur?: number;
  tdur?: number;
  args?: { name?: string; data?: { message?: string } };
}

/** Runs the page's scenario `name` with `args` and returns what it resolves to. */
export async function callScenario<T>(page: Page, name: string, ...args: unknown[]): Promise<T> {
  return page.evaluate(
    ([n, a]) =>
      (window as unknown as { scenarios: Record<string, (...x: unknown[]) => unknown> }).scenarios[n]!(
        ...(a as unknown[]),
      ),
    [name, args] as const,
  ) as Promise<T>;
}
