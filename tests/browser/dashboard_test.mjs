// Browser test of the dashboard (issue 8): Debian's headless Chromium driven by
// playwright-core against the real `rewardaudit serve` on 127.0.0.1 with a temporary
// store. Exit 0 = passed, 1 = failed, 77 = skipped (no chromium or no node_modules).
//
//   node tests/browser/dashboard_test.mjs --binary build/rewardaudit [--screenshots DIR]
//
// Scenarios: a spec with an error shows it at its line and column; a rank job submitted
// from the form (tiny config) shows its progress bar reach 100 % and its ranking plot; a
// reward named <img src=x onerror=alert(1)> is rendered as text (no dialog, no <img>);
// a rank job with a ladder shows its ladder table, ladder.svg and its failed candidate;
// the page shows "reconnecting" while the server is down and resumes after a restart.
import { spawn } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, rmSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const SKIP = 77;
const here = dirname(fileURLToPath(import.meta.url));
const args = process.argv.slice(2);
const opt = (name, fallback) => {
  const i = args.indexOf(name);
  return i >= 0 && i + 1 < args.length ? args[i + 1] : fallback;
};
const binary = resolve(opt('--binary', join(here, '../../build/rewardaudit')));
const shots = resolve(opt('--screenshots', join(here, 'screenshots')));
const chromiumPath = process.env.RA_CHROMIUM || '/usr/bin/chromium';

if (!existsSync(chromiumPath)) {
  console.log(`SKIP: no chromium at ${chromiumPath} (scripts/install-deps installs it)`);
  process.exit(SKIP);
}
let chromium;
try {
  chromium = createRequire(import.meta.url)('playwright-core').chromium;
} catch (e) {
  console.log('SKIP: tests/browser/node_modules is missing (run: npm ci --prefix tests/browser)');
  process.exit(SKIP);
}
if (!existsSync(binary)) {
  console.error(`FAIL: no server binary at ${binary}`);
  process.exit(1);
}

const EVIL = '<img src=x onerror=alert(1)>';
const BAD_SPEC = 'param lambda = 1.0 in [0, 5];\nlet along = vx * cos(psi);\noff_track ? -1 : along - lambda * abz(d)';
const GOOD_SPEC = '# stay near the centre\nlet along = vx * cos(psi);\noff_track ? -1 : along - abs(d)';

const work = mkdtempSync(join(tmpdir(), 'ra-browser-'));
const db = join(work, 'dashboard.db');
mkdirSync(shots, { recursive: true });

let server = null;
let browser = null;
const results = [];

function startServer(port) {
  return new Promise((resolveStart, rejectStart) => {
    const child = spawn(binary, ['serve', '--db', db, '--host', '127.0.0.1', '--port', String(port),
      '--workers', '1', '--job-threads', '1', '--log-level', 'warn', '--shutdown-grace', '1'],
    { stdio: ['ignore', 'pipe', 'pipe'] });
    let out = '';
    const timer = setTimeout(() => rejectStart(new Error(`server did not start: ${out}`)), 20000);
    child.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/listening on http:\/\/[^:]+:(\d+)/);
      if (m) {
        clearTimeout(timer);
        resolveStart({ child, port: Number(m[1]) });
      }
    });
    child.stderr.on('data', (d) => { out += d; process.stderr.write(`[server] ${d}`); });
    child.on('exit', (code) => {
      clearTimeout(timer);
      rejectStart(new Error(`server exited with ${code}: ${out}`));
    });
  });
}

function stopServer(child) {
  return new Promise((res) => {
    if (!child || child.exitCode !== null) return res();
    const kill = setTimeout(() => child.kill('SIGKILL'), 10000);
    child.once('exit', () => { clearTimeout(kill); res(); });
    child.kill('SIGTERM');
  });
}

async function step(name, fn) {
  const t0 = Date.now();
  try {
    await fn();
    results.push({ name, ok: true });
    console.log(`ok   ${name} (${Date.now() - t0} ms)`);
  } catch (e) {
    results.push({ name, ok: false });
    console.log(`FAIL ${name}: ${e && e.stack ? e.stack : e}`);
  }
}

function expect(cond, message) {
  if (!cond) throw new Error(message);
}

async function main() {
  server = await startServer(0);
  const base = `http://127.0.0.1:${server.port}`;
  browser = await chromium.launch({
    executablePath: chromiumPath,
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
      '--disable-component-update', '--disable-sync', '--disable-dev-shm-usage'],
  });
  const context = await browser.newContext({ viewport: { width: 1200, height: 900 } });
  const page = await context.newPage();
  const dialogs = [];
  page.on('dialog', async (d) => { dialogs.push(d.message()); await d.dismiss(); });
  const pageErrors = [];
  page.on('pageerror', (e) => pageErrors.push(String(e)));
  page.setDefaultTimeout(20000);

  await step('the page loads and connects', async () => {
    await page.goto(`${base}/`);
    await page.waitForSelector('#conn.ok');
    expect(await page.isVisible('#view-jobs'), 'the jobs list is the start page');
    await page.screenshot({ path: join(shots, '01-empty.png') });
  });

  await step('a spec with an error shows it at its line and column', async () => {
    await page.click('a[href="#/new"] >> nth=0');
    await page.waitForSelector('#view-new:not([hidden])');
    await page.fill('#spec-source', BAD_SPEC);
    await page.waitForFunction(() => /line 3, column/.test(document.getElementById('spec-status').textContent));
    const status = await page.textContent('#spec-status');
    expect(/abz/.test(status) || /unknown/i.test(status), `status names the problem: ${status}`);
    const gutterErr = await page.textContent('#spec-gutter .err');
    expect(gutterErr.includes('3'), `gutter highlights line 3: ${gutterErr}`);
    const excerpt = await page.textContent('#spec-excerpt');
    expect(excerpt.startsWith('3 | off_track'), `excerpt shows line 3: ${excerpt}`);
    const caretLine = excerpt.split('\n')[1];
    const col = caretLine.indexOf('^') - '  | '.length;
    const line3 = BAD_SPEC.split('\n')[2];
    expect(line3.slice(col).startsWith('abz'), `caret under "abz" (col ${col}): ${caretLine}`);
    await page.click('#spec-goto');
    const sel = await page.evaluate(() => document.getElementById('spec-source').selectionStart);
    expect(BAD_SPEC.slice(sel).startsWith('abz'), 'Go to the error selects the position');
    await page.screenshot({ path: join(shots, '02-spec-error.png'), fullPage: true });
  });

  let jobId = '';
  await step('a rank job submitted from the form reaches 100 % and shows its ranking plot', async () => {
    await page.fill('#spec-source', GOOD_SPEC);
    await page.waitForFunction(() => document.getElementById('spec-status').textContent.startsWith('✓ valid'));
    await page.fill('#spec-name', EVIL);
    await page.fill('#cfg-tracks', '2');
    await page.fill('#cfg-iterations', '8');
    await page.fill('#cfg-max-steps', '40');
    await page.click('#submit-rank');
    await page.waitForURL(/#\/jobs\/job_/);
    jobId = decodeURIComponent(page.url().split('#/jobs/')[1]);
    const seen = new Set();
    const deadline = Date.now() + 120000;
    for (;;) {
      const p = await page.getAttribute('#job-summary .progress', 'data-progress').catch(() => null);
      if (p !== null) seen.add(Number(p));
      const state = await page.textContent('#job-state').catch(() => '');
      if (/succeeded/.test(state)) break;
      expect(!/failed|cancelled/.test(state), `job ended ${state}`);
      expect(Date.now() < deadline, 'job did not finish in 120 s');
      await page.waitForTimeout(200);
    }
    await page.waitForSelector('#job-summary .progress[data-progress="100"]');
    await page.waitForFunction(() => {
      const img = document.querySelector('#plot-ranking img');
      return img && img.complete && img.naturalWidth > 0;
    });
    const size = await page.evaluate(() => {
      const img = document.querySelector('#plot-ranking img');
      return [img.naturalWidth, img.naturalHeight];
    });
    expect(size[0] === 800 && size[1] === 500, `ranking plot is 800×500: ${size}`);
    console.log(`     progress values seen: ${[...seen].sort((a, b) => a - b).join(', ')}`);
    await page.waitForFunction(() => {
      const img = document.querySelector('#plot-trajectories img');
      return img && img.complete && img.naturalWidth > 0;
    });
    await page.locator('#plot-ranking').scrollIntoViewIfNeeded();
    await page.screenshot({ path: join(shots, '03-job.png'), fullPage: true });
  });

  await step('a reward named <img src=x onerror=alert(1)> renders as text', async () => {
    const cell = await page.locator('#ranking-table th[scope=row]').first().textContent();
    expect(cell === EVIL, `the candidate cell holds the name as text: ${cell}`);
    const injected = await page.evaluate(() => document.querySelectorAll('img[src="x"], img:not([src])').length);
    expect(injected === 0, 'no <img> element was created from the name');
    const listed = await page.locator('ul.candidates li').first().textContent();
    expect(listed === EVIL, `candidate list shows the name: ${listed}`);
    const svg = await page.evaluate(async (id) => (await fetch(`/v1/jobs/${id}/plots/ranking.svg`)).text(), jobId);
    expect(svg.includes('&lt;img src=x onerror=alert(1)&gt;') && !svg.includes(EVIL), 'the SVG escapes the name');
    await page.goto(`${base}/#/`);
    await page.waitForSelector(`tr[data-job="${jobId}"] .state-succeeded`);
    const pct = await page.getAttribute(`tr[data-job="${jobId}"] .progress`, 'data-progress');
    expect(pct === '100', `the list shows 100 %: ${pct}`);
    await page.goto(`${base}/#/new`);
    await page.waitForSelector('#stored-rewards label');
    const stored = await page.locator('#stored-rewards label').first().textContent();
    expect(stored.trim() === EVIL, `stored rewards list shows the name as text: ${stored}`);
    await page.goto(`${base}/#/`);
    await page.waitForSelector(`tr[data-job="${jobId}"]`);
    expect(dialogs.length === 0, `no dialog fired: ${dialogs.join(' | ')}`);
    await page.screenshot({ path: join(shots, '04-list.png'), fullPage: true });
  });

  await step('a rank job with a ladder shows the ladder table, ladder.svg and the failed candidate', async () => {
    // Submitted through the API (the form has no ladder fields): a survivor, a reward that
    // pays for leaving (fails 10 m/s on every track, so 40 m/s is skipped) and one whose
    // value is never finite (listed as failed).
    const body = {
      kind: 'rank',
      rewards: [{ name: 'survive', source: 'off_track ? 0 : 1' }, { name: 'leave', source: 'off_track ? 100 : 0' },
        { name: 'broken', source: 'log(abs(d) - 5)' }],
      tracks: { seed: 0, count: 4 }, mcts: { iterations: 10 }, env: { max_steps: 30 }, references: false,
      ladder: { axis: 'speed', levels: [10, 40] },
    };
    const queued = await page.evaluate(async (b) => {
      const r = await fetch('/v1/jobs', { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(b) });
      return { status: r.status, body: await r.json() };
    }, body);
    expect(queued.status === 202, `ladder job queued: ${JSON.stringify(queued)}`);
    await page.goto(`${base}/#/jobs/${queued.body.id}`);
    await page.waitForSelector('#job-state .state-succeeded', { timeout: 120000 });
    await page.waitForSelector('#ladder-table');
    const rows = await page.locator('#ladder-table tbody tr').allTextContents();
    expect(rows.length === 2, `two ranked candidates in the ladder: ${rows}`);
    expect(rows[0].includes('survive') && rows[1].includes('leave'), `ladder order survive, leave: ${rows}`);
    const heads = await page.locator('#ladder-table thead th').allTextContents();
    expect(heads.includes('10 m/s') && heads.includes('40 m/s'), `level columns: ${heads}`);
    expect(await page.locator('#ladder-table td.skipped').count() === 1, 'leave skips 40 m/s');
    const failed = await page.textContent('#failed-candidates');
    expect(/broken/.test(failed) && /non_finite_reward/.test(failed), `failed candidate listed: ${failed}`);
    const vs = await page.locator('#ranking-table tbody tr').first().locator('td').last().textContent();
    expect(['separated', 'NOT separated (|d| is)', '≈ NOT separated'].includes(vs), `vs next: ${vs}`);
    await page.waitForFunction(() => {
      const img = document.querySelector('#plot-ladder img');
      return img && img.complete && img.naturalWidth > 0;
    });
    const size = await page.evaluate(() => {
      const img = document.querySelector('#plot-ladder img');
      return [img.naturalWidth, img.naturalHeight];
    });
    expect(size[0] === 800 && size[1] === 500, `ladder plot is 800×500: ${size}`);
    await page.locator('#ladder-table').scrollIntoViewIfNeeded();
    await page.screenshot({ path: join(shots, '06-ladder.png'), fullPage: true });
    await page.locator('#plot-ladder').screenshot({ path: join(shots, '07-ladder-plot.png') });
    // The next step watches the jobs list.
    await page.goto(`${base}/#/`);
    await page.waitForSelector(`tr[data-job="${jobId}"] .state-succeeded`);
  });

  await step('a rank job with "learnability": true shows the learner order beside the planner\'s', async () => {
    const body = {
      kind: 'rank',
      rewards: [{ name: 'survive', source: 'off_track ? 0 : 1' }, { name: 'center', source: 'off_track ? -1 : 1 - abs(d)' }],
      tracks: { seed: 0, count: 2 }, mcts: { iterations: 10 }, env: { max_steps: 30 }, references: false,
      analysis: false, learnability: true,
    };
    const queued = await page.evaluate(async (b) => {
      const r = await fetch('/v1/jobs', { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(b) });
      return { status: r.status, body: await r.json() };
    }, body);
    expect(queued.status === 202, `learnability job queued: ${JSON.stringify(queued)}`);
    await page.goto(`${base}/#/jobs/${queued.body.id}`);
    await page.waitForSelector('#job-state .state-succeeded', { timeout: 120000 });
    await page.waitForSelector('#learnability-table');
    const job = await page.evaluate(async (id) => (await fetch(`/v1/jobs/${id}`)).json(), queued.body.id);
    const names = await page.locator('#learnability-table tbody th[scope=row]').allTextContents();
    expect(JSON.stringify(names) === JSON.stringify(job.result.predicted_learner_order),
      `rows in the predicted learner order ${JSON.stringify(job.result.predicted_learner_order)}: ${names}`);
    const learner = await page.textContent('#learnability-table caption');
    expect(learner.startsWith('Learner: can a learner pick this reward up?'), `learner caption: ${learner}`);
    const planner = await page.textContent('#ranking-table caption');
    expect(planner.startsWith('Planner: what does a perfect-model search reach'), `planner caption: ${planner}`);
    const first = job.result.ranking.find((r) => r.name === names[0]);
    const cells = await page.locator('#learnability-table tbody tr').first().locator('td').allTextContents();
    expect(cells[1] === String(first.rank), `planner rank beside the learner's: ${cells}`);
    expect(cells[2].startsWith(String(first.learnability.effective_horizon)) || cells[2].startsWith('>'),
      `effective horizon ${first.learnability.effective_horizon}: ${cells}`);
  });

  await step('a compare job shows the equivalence classes and the distance heatmap', async () => {
    const body = {
      kind: 'compare',
      rewards: [{ name: 'r4', source: 'off_track ? 0 : 1' }, { name: 'r5', source: 'off_track ? -1 : 1' },
        { name: 'center', source: 'off_track ? -1 : 1 - abs(d)' }],
      compare: { tracks: 2, transitions: 500, bootstrap: 10 }, env: { max_steps: 100 },
    };
    const queued = await page.evaluate(async (b) => {
      const r = await fetch('/v1/jobs', { method: 'POST', body: JSON.stringify(b) });
      return { status: r.status, body: await r.json() };
    }, body);
    expect(queued.status === 202, `compare job queued: ${JSON.stringify(queued)}`);
    await page.goto(`${base}/#/jobs/${queued.body.id}`);
    await page.waitForSelector('#job-state .state-succeeded', { timeout: 120000 });
    await page.waitForSelector('#classes-table');
    const rows = await page.locator('#classes-table tbody tr').allTextContents();
    expect(rows.length === 2 && rows[0].includes('r4, r5') && rows[1].includes('center'), `two classes: ${rows}`);
    await page.waitForFunction(() => {
      const img = document.querySelector('#plot-distance img');
      return img && img.complete && img.naturalWidth > 0;
    }, null, { timeout: 30000 });
    await page.locator('#classes-table').scrollIntoViewIfNeeded();
    await page.screenshot({ path: join(shots, '09-compare.png'), fullPage: true });
    await page.goto(`${base}/#/`);
    await page.waitForSelector(`tr[data-job="${jobId}"] .state-succeeded`);
  });

  await step('a study job shows its agreement table and the study\'s SVGs', async () => {
    const body = {
      kind: 'study',
      rewards: [{ name: 'survive', source: 'off_track ? 0 : 1' }, { name: 'center', source: 'off_track ? -100 : 1 - abs(d)' }],
      study: {
        speed_ladder: { axis: 'speed', levels: [10, 20] }, budget_ladder: { axis: 'iterations', levels: [5, 10] },
        dqn_checkpoints: [1000, 2000], dqn_steps: 2000, train_seeds: 2, tracks: { count: 3 }, iterations: 10,
        max_steps: 60, bootstrap: 100,
      },
    };
    const queued = await page.evaluate(async (b) => {
      const r = await fetch('/v1/jobs', { method: 'POST', body: JSON.stringify(b) });
      return { status: r.status, body: await r.json() };
    }, body);
    expect(queued.status === 202, `study job queued: ${JSON.stringify(queued)}`);
    await page.goto(`${base}/#/jobs/${queued.body.id}`);
    await page.waitForSelector('#job-state .state-succeeded', { timeout: 120000 });
    await page.waitForSelector('#study-table');
    const rows = await page.locator('#study-table tbody tr').allTextContents();
    // Two speed levels, the areas and the budget comparison, for the one rollout policy.
    expect(rows.length === 4, `four agreement rows: ${rows}`);
    expect(rows[0].includes('10 m/s') && rows[2].includes('areas'), `rows name the levels: ${rows}`);
    await page.waitForFunction(() => {
      const imgs = [...document.querySelectorAll('#study-plots img')];
      return imgs.length === 2 && imgs.every((img) => img.complete && img.naturalWidth > 0);
    }, null, { timeout: 30000 });
    await page.locator('#study-table').scrollIntoViewIfNeeded();
    await page.screenshot({ path: join(shots, '08-study.png'), fullPage: true });
    await page.goto(`${base}/#/`);
    await page.waitForSelector(`tr[data-job="${jobId}"] .state-succeeded`);
  });

  await step('the page says "reconnecting" while the server is down and resumes', async () => {
    const port = server.port;
    await stopServer(server.child);
    await page.waitForSelector('#conn.down', { timeout: 15000 });
    const text = await page.textContent('#conn');
    expect(/reconnecting/.test(text), `connection indicator: ${text}`);
    await page.screenshot({ path: join(shots, '05-reconnecting.png') });
    server = await startServer(port);
    await page.waitForSelector('#conn.ok', { timeout: 30000 });
    await page.waitForSelector(`tr[data-job="${jobId}"] .state-succeeded`);
  });

  await step('keyboard: Tab reaches the links and buttons with a visible focus', async () => {
    await page.goto(`${base}/#/`);
    await page.waitForSelector('#conn.ok');
    const tags = [];
    for (let i = 0; i < 8; i++) {
      await page.keyboard.press('Tab');
      tags.push(await page.evaluate(() => {
        const el = document.activeElement;
        const style = getComputedStyle(el);
        return `${el.tagName}:${style.outlineStyle !== 'none' ? 'outline' : 'none'}`;
      }));
    }
    expect(tags.some((t) => t.startsWith('A:outline')), `links get focus with an outline: ${tags}`);
    expect(tags.some((t) => t.startsWith('BUTTON') || t.startsWith('SELECT')), `controls are reachable: ${tags}`);
  });

  expect(pageErrors.length === 0, `no page errors: ${pageErrors.join(' | ')}`);
}

let failed = false;
try {
  await main();
} catch (e) {
  failed = true;
  console.log(`FAIL setup: ${e && e.stack ? e.stack : e}`);
} finally {
  if (browser) await browser.close().catch(() => {});
  if (server) await stopServer(server.child);
  rmSync(work, { recursive: true, force: true });
}
const passed = results.filter((r) => r.ok).length;
const failedCount = results.length - passed;
console.log(`screenshots in ${shots}`);
console.log(`${passed} passed, ${failedCount} failed`);
process.exit(failed || failedCount > 0 ? 1 : 0);
