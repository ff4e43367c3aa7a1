// Prints one closing line over both runners ("Tests: N passed, M failed, K skipped") from their JSON reports.
import { existsSync, readdirSync, readFileSync } from 'node:fs';

let passed = 0;
let failed = 0;
let skipped = 0;
if (existsSync('test-results/vitest.json')) {
  const v = JSON.parse(readFileSync('test-results/vitest.json', 'utf8'));
  passed += v.numPassedTests ?? 0;
  failed += v.numFailedTests ?? 0;
  skipped += (v.numPendingTests ?? 0) + (v.numTodoTests ?? 0);
}
if (existsSync('test-results/playwright.json')) {
  const p = JSON.parse(readFileSync('test-results/playwright.json', 'utf8'));
  passed += (p.stats?.expected ?? 0) + (p.stats?.flaky ?? 0);
  failed += p.stats?.unexpected ?? 0;
  skipped += p.stats?.skipped ?? 0;
}
console.log(`Tests: ${passed} passed, ${failed} failed, ${skipped} skipped`);
// The fault suite's cases by door (tests/support/faultCounts.ts writes one file per property).
if (existsSync('test-results/faults')) {
  const doors = new Map();
  for (const name of readdirSync('test-results/faults').filter((n) => n.endsWith('.json'))) {
    const c = JSON.parse(readFileSync(`test-results/faults/${name}`, 'utf8'));
    const d = doors.get(c.door) ?? { tried: 0, passed: 0 };
    doors.set(c.door, { tried: d.tried + c.tried, passed: d.passed + c.passed });
  }
  if (doors.size)
    console.log(
      `Fault cases: ${[...doors].map(([door, d]) => `${door} ${d.passed}/${d.tried} passed`).join(', ')}`,
    );
}
process.exit(failed > 0 ? 1 : 0);
