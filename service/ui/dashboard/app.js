// rewardaudit dashboard: plain JavaScript, no build step, no third-party code.
//
// Safety rule of this file: every string that comes from the server or the user is put
// into the page with textContent / text nodes (the h() helper) or as an attribute value
// set with setAttribute on attributes that cannot run code; innerHTML is never used.
'use strict';

(() => {
  const TOKEN_KEY = 'rewardaudit.token';
  const POLL_MS = 1000;          // normal polling interval
  const HIDDEN_POLL_MS = 5000;   // while the tab is in the background
  const MAX_BACKOFF_MS = 15000;  // longest wait between retries when the server is away
  const VALIDATE_DEBOUNCE_MS = 300;
  const FINAL_STATES = new Set(['succeeded', 'failed', 'cancelled']);
  const STATE_ICON = { queued: '◷', running: '▶', succeeded: '✓', failed: '✗', cancelled: '⊘' };

  const $ = (id) => document.getElementById(id);

  // h('a', {href: '#/x', class: 'c'}, 'text', child, …): strings become text nodes.
  function h(tag, attrs, ...children) {
    const el = document.createElement(tag);
    for (const [k, v] of Object.entries(attrs || {})) {
      if (v === undefined || v === null || v === false) continue;
      if (k === 'class') el.className = v;
      else if (k.startsWith('on') && typeof v === 'function') el.addEventListener(k.slice(2), v);
      else el.setAttribute(k, v === true ? '' : String(v));
    }
    for (const c of children.flat()) {
      if (c === undefined || c === null || c === false) continue;
      el.append(c instanceof Node ? c : document.createTextNode(String(c)));
    }
    return el;
  }

  function clear(el) {
    while (el.firstChild) el.removeChild(el.firstChild);
  }

  function announce(text) {
    const a = $('announce');
    a.textContent = '';
    window.setTimeout(() => { a.textContent = text; }, 30);
  }

  // ---------------------------------------------------------------- HTTP + token

  class ApiError extends Error {
    constructor(status, error) {
      super((error && error.message) || `HTTP ${status}`);
      this.status = status;
      this.error = error || {};
    }
  }
  class NetworkError extends Error {}

  let tokenPrompt = null;  // one shared prompt when several 401s arrive together

  function askToken(reason) {
    if (tokenPrompt) return tokenPrompt;
    const dialog = $('token-dialog');
    const input = $('token-input');
    tokenPrompt = new Promise((resolve) => {
      const title = $('token-title');
      title.textContent = reason ? `API token (${reason})` : 'API token';
      input.value = '';
      const done = () => {
        dialog.removeEventListener('close', done);
        const ok = dialog.returnValue === 'ok' && input.value.trim() !== '';
        if (ok) sessionStorage.setItem(TOKEN_KEY, input.value.trim());
        tokenPrompt = null;
        updateTokenButton();
        resolve(ok);
      };
      dialog.addEventListener('close', done);
      dialog.returnValue = '';
      dialog.showModal();
      input.focus();
    });
    return tokenPrompt;
  }

  function updateTokenButton() {
    $('token-button').textContent = sessionStorage.getItem(TOKEN_KEY) ? 'Change token' : 'Set token';
  }

  async function api(method, path, body) {
    for (let attempt = 0; attempt < 3; attempt++) {
      const headers = { Accept: 'application/json' };
      if (body !== undefined) headers['Content-Type'] = 'application/json';
      const token = sessionStorage.getItem(TOKEN_KEY);
      if (token) headers.Authorization = `Bearer ${token}`;
      let res;
      try {
        res = await fetch(path, {
          method, headers, cache: 'no-store',
          body: body === undefined ? undefined : JSON.stringify(body),
        });
      } catch (e) {
        throw new NetworkError(String(e));
      }
      const text = await res.text().catch(() => '');
      let data = null;
      try { data = text ? JSON.parse(text) : null; } catch (e) { data = null; }
      if (res.status === 401) {
        if (token) sessionStorage.removeItem(TOKEN_KEY);
        const why = method === 'GET' ? 'this server needs a token to read' : 'required for this action';
        const again = await askToken(token ? 'the stored one was refused' : why);
        if (again) continue;
      }
      if (!res.ok) throw new ApiError(res.status, data && data.error);
      return { status: res.status, data };
    }
    throw new ApiError(401, { code: 'unauthorized', message: 'no valid token' });
  }

  // A token in the address's fragment (http://127.0.0.1:8080/#token=…, as `serve` with a
  // read token suggests) is kept for this tab and taken out of the address bar and
  // history. The fragment never reaches the server or its logs.
  function takeTokenFromFragment() {
    const m = /(?:^#|[#&?])token=([^&]*)/.exec(window.location.hash);
    if (!m) return;
    const token = decodeURIComponent(m[1]).trim();
    if (token) sessionStorage.setItem(TOKEN_KEY, token);
    const rest = window.location.hash.replace(m[0], m[0].startsWith('#') ? '#' : '').replace(/^#[&?]/, '#');
    window.history.replaceState(null, '', window.location.pathname + window.location.search + (rest === '#' ? '' : rest));
  }

  // An <img> or a link cannot send the token, so with one set, plots and artifacts are
  // fetched with it and shown from a blob: URL (revoked when replaced). Without a token
  // the plain URL is used (the browser caches it).
  async function withToken(url) {
    const token = sessionStorage.getItem(TOKEN_KEY);
    if (!token) return { url, revoke: () => {} };
    const res = await fetch(url, { headers: { Authorization: `Bearer ${token}` } });
    if (!res.ok) return { url, revoke: () => {}, status: res.status };
    const blobUrl = URL.createObjectURL(await res.blob());
    return { url: blobUrl, revoke: () => URL.revokeObjectURL(blobUrl) };
  }

  // A link to a server resource that carries the token when one is set.
  function resourceLink(url, text) {
    const a = h('a', { href: url }, text);
    a.addEventListener('click', async (ev) => {
      if (!sessionStorage.getItem(TOKEN_KEY)) return;
      ev.preventDefault();
      const got = await withToken(url).catch(() => null);
      if (got && !got.status) {
        window.open(got.url, '_blank', 'noopener');
        window.setTimeout(got.revoke, 60000);
      } else {
        announce(`Could not open ${text}: ${got ? `HTTP ${got.status}` : 'cannot reach the server'}`);
      }
    });
    return a;
  }

  // Server away (network error, 502/503/504): keep retrying and say so.
  function isOutage(e) {
    return e instanceof NetworkError || (e instanceof ApiError && [502, 503, 504].includes(e.status));
  }

  function describeError(e) {
    if (e instanceof NetworkError) return 'cannot reach the server';
    const err = (e && e.error) || {};
    let text = err.message || String(e.message || e);
    if (err.field) text = `${err.field}: ${text}`;
    return err.code ? `${text} (${err.code})` : text;
  }

  // ---------------------------------------------------------------- connection state

  let failures = 0;
  let pollTimer = 0;
  let connected = null;

  function setConnected(ok, retryMs) {
    const el = $('conn');
    if (ok) {
      if (connected !== true) el.textContent = '● connected';
      el.className = 'conn ok';
      if (connected === false) announce('Connection to the server is back.');
    } else {
      el.textContent = `○ reconnecting… (next try in ${Math.round(retryMs / 1000)} s)`;
      el.className = 'conn down';
    }
    connected = ok;
  }

  function nextDelay() {
    if (failures > 0) return Math.min(MAX_BACKOFF_MS, POLL_MS * 2 ** (failures - 1));
    return document.hidden ? HIDDEN_POLL_MS : POLL_MS;
  }

  async function poll() {
    window.clearTimeout(pollTimer);
    const route = currentRoute();
    try {
      await refresh(route);
      failures = 0;
      setConnected(true);
    } catch (e) {
      if (isOutage(e)) {
        failures++;
        setConnected(false, nextDelay());
      } else {
        failures = 0;
        setConnected(true);
        showViewError(route, e);
      }
    }
    pollTimer = window.setTimeout(poll, nextDelay());
  }

  function pollNow() {
    failures = Math.min(failures, 1);
    poll();
  }

  // ---------------------------------------------------------------- formatting

  function formatEta(s) {
    if (s === null || s === undefined || !isFinite(s)) return '—';
    s = Math.max(0, Math.round(s));
    if (s < 60) return `${s} s`;
    if (s < 3600) return `${Math.floor(s / 60)} min ${s % 60} s`;
    return `${Math.floor(s / 3600)} h ${Math.floor((s % 3600) / 60)} min`;
  }

  function formatTime(iso) {
    if (!iso) return '—';
    const d = new Date(iso);
    return isNaN(d.getTime()) ? String(iso) : d.toLocaleString();
  }

  function fixed(v, digits) {
    return typeof v === 'number' && isFinite(v) ? v.toFixed(digits) : '—';
  }

  function stateBadge(state) {
    return h('span', { class: `state state-${String(state).replace(/[^a-z]/g, '')}` },
      `${STATE_ICON[state] || '?'} ${state}`);
  }

  function progressBar(progress, label) {
    const pct = Math.max(0, Math.min(100, Math.round((Number(progress) || 0) * 100)));
    const fill = h('div', { class: 'fill' });
    fill.style.width = `${pct}%`;
    return h('div', {
      class: 'progress', role: 'progressbar', 'aria-valuemin': 0, 'aria-valuemax': 100,
      'aria-valuenow': pct, 'aria-label': label || 'progress', 'data-progress': pct,
    }, fill, h('span', { class: 'pct' }, `${pct} %`));
  }

  function updateProgressBar(bar, progress) {
    const pct = Math.max(0, Math.min(100, Math.round((Number(progress) || 0) * 100)));
    bar.setAttribute('aria-valuenow', pct);
    bar.setAttribute('data-progress', pct);
    bar.querySelector('.fill').style.width = `${pct}%`;
    bar.querySelector('.pct').textContent = `${pct} %`;
  }

  // ---------------------------------------------------------------- routing

  function currentRoute() {
    const hash = window.location.hash || '#/';
    let m = hash.match(/^#\/jobs\/([A-Za-z0-9_-]+)$/);
    if (m) return { view: 'job', id: m[1] };
    if (hash === '#/new') return { view: 'new' };
    return { view: 'jobs' };
  }

  function showRoute() {
    const route = currentRoute();
    for (const v of ['jobs', 'new', 'job']) $(`view-${v}`).hidden = v !== route.view;
    if (route.view === 'new') enterNewView();
    if (route.view === 'job') enterJobView(route.id);
    const heading = $(`view-${route.view}`).querySelector('h2');
    if (heading && document.activeElement !== $('spec-name')) {
      heading.setAttribute('tabindex', '-1');
      heading.focus({ preventScroll: false });
    }
    pollNow();
  }

  function refresh(route) {
    if (route.view === 'jobs') return refreshJobs();
    if (route.view === 'job') return refreshJob(route.id);
    return api('GET', '/healthz');  // keeps the connection indicator honest on the form
  }

  function showViewError(route, e) {
    if (route.view === 'jobs') {
      $('jobs-caption').textContent = `Could not load jobs: ${describeError(e)}`;
    } else if (route.view === 'job') {
      const s = $('job-summary');
      clear(s);
      s.append(h('p', { class: 'error-box', role: 'alert' }, describeError(e)));
      clear($('job-body'));
      jobView.renderedKey = '';
    }
  }

  // ---------------------------------------------------------------- jobs list

  let listLimit = 50;
  const jobRows = new Map();  // job id → {tr, cells}

  function jobsQuery() {
    const q = new URLSearchParams({ limit: String(listLimit) });
    if ($('filter-state').value) q.set('state', $('filter-state').value);
    if ($('filter-kind').value) q.set('kind', $('filter-kind').value);
    return `/v1/jobs?${q}`;
  }

  function makeJobRow(job) {
    const link = h('a', { href: `#/jobs/${encodeURIComponent(job.id)}` }, job.id);
    const cells = {
      kind: h('td', {}), state: h('td', {}), progress: h('td', {}), eta: h('td', {}), created: h('td', {}),
    };
    const bar = progressBar(0, `progress of ${job.id}`);
    cells.progress.append(bar);
    const tr = h('tr', { 'data-job': job.id }, h('td', {}, link), cells.kind, cells.state, cells.progress,
      cells.eta, cells.created);
    return { tr, cells, bar, state: null };
  }

  function updateJobRow(row, job) {
    row.cells.kind.textContent = job.kind;
    if (row.state !== job.state) {
      clear(row.cells.state);
      row.cells.state.append(stateBadge(job.state));
      row.state = job.state;
    }
    updateProgressBar(row.bar, job.state === 'succeeded' ? 1 : job.progress);
    row.cells.eta.textContent = job.state === 'running' ? formatEta(job.eta_s) : '—';
    row.cells.created.textContent = formatTime(job.created_at);
    row.cells.created.title = job.created_at || '';
  }

  // "Workers: 2 — 1 running, 1 idle" from /healthz (worker processes and their states).
  function showWorkers(health) {
    const ex = health && health.executor;
    if (!ex || !Array.isArray(ex.workers)) {
      $('workers').textContent = ex ? `Workers: ${ex.count} (in-process threads)` : '';
      return;
    }
    const count = (s) => ex.workers.filter((w) => w.state === s).length;
    const crashing = ex.workers.filter((w) => w.crash_streak > 0).length;
    $('workers').textContent = `Workers: ${ex.workers.length} — ${count('running')} running, ${count('idle')} idle` +
      (count('down') ? `, ${count('down')} restarting` : '') + (crashing ? ` · ${crashing} crashed recently` : '');
  }

  // "· 3 live worker processes on 2 hosts" from /v1/workers: every worker sharing the
  // store, on any host (docs/scale-out.md); the tooltip lists host, load and heartbeat.
  function showLiveWorkers(list) {
    const el = $('live-workers');
    const workers = (list && list.workers) || [];
    if (!workers.length) { el.textContent = ''; el.title = ''; return; }
    const hosts = new Set(workers.map((w) => w.host)).size;
    el.textContent = ` · ${workers.length} live worker process${workers.length === 1 ? '' : 'es'} on ` +
      `${hosts} host${hosts === 1 ? '' : 's'}, ${list.running}/${list.slots} slots busy`;
    el.title = workers.map((w) => `${w.id} on ${w.host}: ${w.running}/${w.concurrency} running, ` +
      `load avg ${fixed(w.load_avg_1m, 2)}, heartbeat ${fixed(w.heartbeat_age_s, 1)} s ago${w.state === 'draining' ? ', draining' : ''}`).join('\n');
  }

  async function refreshJobs() {
    api('GET', '/healthz').then((r) => showWorkers(r.data), () => {});
    api('GET', '/v1/workers').then((r) => showLiveWorkers(r.data), () => {});
    const { data } = await api('GET', jobsQuery());
    const jobs = (data && data.jobs) || [];
    const body = $('jobs-body');
    const seen = new Set();
    jobs.forEach((job) => {
      let row = jobRows.get(job.id);
      if (!row) {
        row = makeJobRow(job);
        jobRows.set(job.id, row);
      }
      updateJobRow(row, job);
      seen.add(job.id);
    });
    for (const [id, row] of jobRows) {
      if (!seen.has(id)) {
        row.tr.remove();
        jobRows.delete(id);
      }
    }
    // Reorder only when the order changed (moving a focused row would drop its focus).
    const want = jobs.map((j) => jobRows.get(j.id).tr);
    const have = Array.from(body.children);
    if (want.length !== have.length || want.some((tr, i) => tr !== have[i])) {
      want.forEach((tr) => body.appendChild(tr));
    }
    $('jobs-empty').hidden = jobs.length > 0;
    $('jobs-more').hidden = !data.next_page_token || jobs.length < listLimit || listLimit >= 200;
    $('jobs-caption').textContent = 'Newest first; updates every second.';
  }

  // ---------------------------------------------------------------- reward form

  let validateTimer = 0;
  let validateSeq = 0;
  let lastError = null;  // {line, col} of the shown DSL error

  function utf8ColumnToIndex(line, col) {
    // The server's column is 1-based in bytes; find the matching UTF-16 index.
    const enc = new TextEncoder();
    let bytes = 0;
    let i = 0;
    for (const ch of line) {
      if (bytes >= col - 1) break;
      bytes += enc.encode(ch).length;
      i += ch.length;
    }
    return i;
  }

  function renderGutter(errorLine) {
    const src = $('spec-source').value;
    const lines = src.split('\n').length;
    const g = $('spec-gutter');
    clear(g);
    for (let i = 1; i <= Math.max(lines, 1); i++) {
      g.append(h('span', { class: i === errorLine ? 'ln err' : 'ln' }, i === errorLine ? `▶${i}` : String(i)), '\n');
    }
    g.scrollTop = $('spec-source').scrollTop;
  }

  function showSpecOk(data) {
    lastError = null;
    const status = $('spec-status');
    status.className = 'spec-status ok';
    const vars = (data.variables || []).map((v) => (typeof v === 'string' ? v : v.name)).filter(Boolean);
    const warnings = (data.audit && data.audit.warnings) || [];
    status.textContent = `✓ valid${vars.length ? ` · reads ${vars.join(', ')}` : ''}` +
      `${warnings.length ? ` · ${warnings.length} audit warning${warnings.length > 1 ? 's' : ''}` : ''}`;
    const ex = $('spec-excerpt');
    clear(ex);
    ex.hidden = warnings.length === 0;
    warnings.forEach((w) => ex.append(`⚠ ${w.code || 'warning'}: ${w.message || ''}\n`));
    $('spec-goto').hidden = true;
    $('spec-source').removeAttribute('aria-invalid');
    renderGutter(0);
  }

  function showSpecError(err) {
    const status = $('spec-status');
    status.className = 'spec-status bad';
    const line = Number(err.line) || 0;
    const col = Number(err.col) || 0;
    status.textContent = line ? `✗ line ${line}, column ${col}: ${err.message}` : `✗ ${err.message || 'invalid'}`;
    const ex = $('spec-excerpt');
    clear(ex);
    if (line) {
      const text = $('spec-source').value.split('\n')[line - 1] || '';
      const idx = utf8ColumnToIndex(text, col);
      const num = String(line);
      ex.append(h('span', { class: 'ex-line' }, `${num} | ${text}`), '\n',
        h('span', { class: 'caret' }, `${' '.repeat(num.length)} | ${' '.repeat(idx)}^ ${err.message}`));
      ex.hidden = false;
      lastError = { line, col };
    } else {
      ex.hidden = true;
      lastError = null;
    }
    $('spec-goto').hidden = !lastError;
    $('spec-source').setAttribute('aria-invalid', 'true');
    renderGutter(line);
  }

  async function validateSpec() {
    const source = $('spec-source').value;
    const seq = ++validateSeq;
    if (source.trim() === '') {
      $('spec-status').className = 'spec-status';
      $('spec-status').textContent = 'Type a reward, e.g. off_track ? -1 : cos(psi) - abs(d)';
      $('spec-excerpt').hidden = true;
      $('spec-goto').hidden = true;
      renderGutter(0);
      return;
    }
    $('spec-status').className = 'spec-status';
    $('spec-status').textContent = 'checking…';
    try {
      const { data } = await api('POST', '/v1/validate', { source });
      if (seq === validateSeq) showSpecOk(data || {});
    } catch (e) {
      if (seq !== validateSeq) return;
      if (e instanceof ApiError && e.error && (e.error.line || e.status === 400 || e.status === 422)) {
        showSpecError(e.error);
      } else {
        $('spec-status').className = 'spec-status bad';
        $('spec-status').textContent = `Could not check: ${describeError(e)}`;
      }
    }
  }

  function gotoError() {
    if (!lastError) return;
    const ta = $('spec-source');
    const lines = ta.value.split('\n');
    let offset = 0;
    for (let i = 0; i < lastError.line - 1 && i < lines.length; i++) offset += lines[i].length + 1;
    offset += utf8ColumnToIndex(lines[lastError.line - 1] || '', lastError.col);
    ta.focus();
    ta.setSelectionRange(offset, Math.min(ta.value.length, offset + 1));
  }

  async function loadStoredRewards() {
    const box = $('stored-rewards');
    try {
      const { data } = await api('GET', '/v1/rewards?limit=200');
      const rewards = (data && data.rewards) || [];
      const checked = new Set(Array.from(box.querySelectorAll('input:checked')).map((i) => i.value));
      clear(box);
      if (rewards.length === 0) box.append(h('span', { class: 'muted' }, 'No stored rewards yet.'));
      rewards.forEach((r) => {
        box.append(h('label', { class: 'check' },
          h('input', { type: 'checkbox', value: r.id, checked: checked.has(r.id) }), ` ${r.name}`));
      });
    } catch (e) {
      clear(box);
      box.append(h('span', { class: 'muted' }, `Could not list rewards: ${describeError(e)}`));
    }
  }

  function enterNewView() {
    loadStoredRewards();
    renderGutter(lastError ? lastError.line : 0);
  }

  function intField(id, field) {
    const v = Number($(id).value);
    if (!Number.isInteger(v) || v < 0) throw new ApiError(422, { field, message: 'must be a whole number ≥ 0' });
    return v;
  }

  async function submitRank(ev) {
    ev.preventDefault();
    const status = $('submit-status');
    const name = $('spec-name').value.trim();
    const source = $('spec-source').value;
    if (!name) {
      status.textContent = 'Give the reward a name first.';
      $('spec-name').focus();
      return;
    }
    if (!source.trim()) {
      status.textContent = 'Paste a reward spec first.';
      $('spec-source').focus();
      return;
    }
    const button = $('submit-rank');
    button.disabled = true;
    status.textContent = 'submitting…';
    try {
      const config = {
        tracks: { seed: intField('cfg-seed', 'tracks.seed'), count: intField('cfg-tracks', 'tracks.count') },
        mcts: { iterations: intField('cfg-iterations', 'mcts.iterations') },
        env: { max_steps: intField('cfg-max-steps', 'env.max_steps') },
      };
      const reward = await api('POST', '/v1/rewards', { name, source });
      const ids = [reward.data.id];
      $('stored-rewards').querySelectorAll('input:checked').forEach((i) => {
        if (!ids.includes(i.value)) ids.push(i.value);
      });
      const job = await api('POST', '/v1/jobs', { kind: 'rank', rewards: ids, ...config });
      status.textContent = job.data.cached ? `Answered from the store: ${job.data.id}` : `Queued ${job.data.id}`;
      announce(status.textContent);
      window.location.hash = `#/jobs/${encodeURIComponent(job.data.id)}`;
    } catch (e) {
      if (e instanceof ApiError && e.error && e.error.line) showSpecError(e.error);
      status.textContent = `Not submitted: ${e instanceof ApiError && e.status === 409
        ? 'a reward with this name but a different source is stored; choose another name'
        : describeError(e)}`;
    } finally {
      button.disabled = false;
    }
  }

  // ---------------------------------------------------------------- job page

  const jobView = { id: '', renderedKey: '', bar: null };

  function enterJobView(id) {
    if (jobView.id !== id) {
      jobView.id = id;
      jobView.renderedKey = '';
      clear($('job-summary'));
      clear($('job-body'));
    }
  }

  function summaryList(job) {
    const bar = progressBar(job.state === 'succeeded' ? 1 : job.progress, `progress of ${job.id}`);
    jobView.bar = bar;
    const eta = h('dd', { id: 'job-eta' }, job.state === 'running' ? formatEta(job.eta_s) : '—');
    const dl = h('dl', { class: 'summary' },
      h('dt', {}, 'State'), h('dd', { id: 'job-state' }, stateBadge(job.state)),
      h('dt', {}, 'Kind'), h('dd', {}, job.kind),
      h('dt', {}, 'Progress'), h('dd', {}, bar),
      h('dt', {}, 'ETA'), eta,
      h('dt', {}, 'Created'), h('dd', {}, formatTime(job.created_at)),
      h('dt', {}, 'Started'), h('dd', {}, formatTime(job.started_at)),
      h('dt', {}, 'Finished'), h('dd', {}, formatTime(job.finished_at)),
      h('dt', {}, 'Attempts'), h('dd', {}, `${job.attempts || 0}` +
        (job.crashes ? ` (${job.crashes} ended by a worker crash)` : '')));
    const parts = [dl];
    if (!FINAL_STATES.has(job.state)) {
      parts.push(h('button', { type: 'button', class: 'secondary', onclick: () => cancelJob(job.id) }, 'Cancel job'));
    }
    if (job.cached) parts.push(h('p', { class: 'muted' }, 'Answered from the store (identical config).'));
    return parts;
  }

  async function cancelJob(id) {
    try {
      await api('POST', `/v1/jobs/${encodeURIComponent(id)}/cancel`);
      announce('Cancel requested.');
    } catch (e) {
      announce(`Could not cancel: ${describeError(e)}`);
    }
    pollNow();
  }

  function plotUrl(id, name, query) {
    const q = query ? `?${new URLSearchParams(query)}` : '';
    return `/v1/jobs/${encodeURIComponent(id)}/plots/${name}.svg${q}`;
  }

  // An <img> of a plot; when it fails, the server's JSON error is fetched and shown.
  function plotFigure(url, alt, caption) {
    const note = h('p', { class: 'plot-error', role: 'status', hidden: true });
    const img = h('img', { alt, width: 800, height: 500, class: 'plot', loading: 'lazy' });
    let current = url;
    let revoke = () => {};
    const explain = async () => {
      note.hidden = false;
      note.textContent = 'Plot unavailable.';
      try {
        const token = sessionStorage.getItem(TOKEN_KEY);
        const res = await fetch(current, { cache: 'no-store', headers: token ? { Authorization: `Bearer ${token}` } : {} });
        const data = await res.json().catch(() => null);
        note.textContent = `Plot unavailable: ${(data && data.error && data.error.message) || `HTTP ${res.status}`}`;
      } catch (e) { note.textContent = 'Plot unavailable: cannot reach the server.'; }
    };
    const show = async (newUrl) => {
      current = newUrl;
      note.hidden = true;
      const got = await withToken(newUrl).catch(() => null);
      if (current !== newUrl) { if (got) got.revoke(); return; }  // replaced meanwhile
      revoke();
      revoke = got ? got.revoke : () => {};
      if (!got || got.status) { explain(); return; }
      img.src = got.url;
    };
    img.addEventListener('error', explain);
    img.addEventListener('load', () => { note.hidden = true; });
    const link = resourceLink(url, 'open SVG');
    const fig = h('figure', {}, img, h('figcaption', {}, caption, ' ', link), note);
    fig.setImage = (newUrl) => { link.href = newUrl; show(newUrl); };
    show(url);
    return fig;
  }

  // The CLI's words: steps separate the pair, or only the |d| tie-break does, or neither.
  function separationText(r) {
    if (r.separated_from_next) return 'separated';
    return r.abs_d_separated_from_next ? 'NOT separated (|d| is)' : '≈ NOT separated';
  }

  // Candidates whose reward was not finite: left out of the ranking, with the reason.
  function failedList(result) {
    const failed = result.failed || [];
    if (failed.length === 0) return [];
    return [h('h4', {}, 'Failed candidates (not ranked)'),
      h('ul', { class: 'failed', id: 'failed-candidates' }, failed.map((f) => {
        const err = f.error || {};
        return h('li', {}, h('strong', {}, f.name), ` — ${err.message || 'failed'}${err.code ? ` (${err.code})` : ''}`);
      }))];
  }

  const LADDER_UNITS = { speed: 'm/s', lane_half_width: 'm', iterations: 'iterations' };

  // Candidate × level mean steps (CI below), the area with its CI, the hardest level
  // passed and whether the area separates a candidate from the next; best first.
  function ladderTable(ladder) {
    const levels = ladder.levels || [];
    const unit = LADDER_UNITS[ladder.axis] || '';
    const cands = ladder.candidates || [];
    const sep = ladder.separated_from_next || [];
    const head = ['#', 'Candidate', ...levels.map((l) => `${l} ${unit}`), 'Area [95 % CI]', 'Hardest passed', 'vs next'];
    const cell = (row) => {
      if (!row || row.skipped) return h('td', { class: 'skipped' }, 'skipped');
      const ci = Array.isArray(row.ci95) ? `[${fixed(row.ci95[0], 1)}, ${fixed(row.ci95[1], 1)}]` : '';
      return h('td', { title: `success ${Math.round((row.success_rate || 0) * 100)} %, mean |d| ${fixed(row.mean_abs_d, 3)} m` },
        fixed(row.mean_steps, 1), h('br', {}), h('span', { class: 'ci' }, ci));
    };
    const body = h('tbody', {}, cands.map((c, i) => {
      const ci = Array.isArray(c.auc_ci95) ? ` [${fixed(c.auc_ci95[0], 3)}, ${fixed(c.auc_ci95[1], 3)}]` : '';
      const passed = c.hardest_passed === null || c.hardest_passed === undefined ? 'none' : `${c.hardest_passed} ${unit}`;
      const vs = i === cands.length - 1 ? '' : sep[i] ? 'separated' : '≈ NOT separated';
      return h('tr', {}, h('td', {}, i + 1), h('th', { scope: 'row' }, c.name),
        levels.map((_, k) => cell((c.levels || [])[k])),
        h('td', {}, `${c.auc_is_upper_bound ? '≤ ' : ''}${fixed(c.auc, 3)}`, h('span', { class: 'ci' }, ci)),
        h('td', {}, passed), h('td', {}, vs));
    }));
    const stopped = cands.some((c) => c.auc_is_upper_bound);
    const note = `${ladder.episodes_run ?? '?'} of ${ladder.episodes_full_grid ?? '?'} candidate episodes of the full grid run. ` +
      `Passing a level: success ≥ ${Math.round((ladder.pass_success_rate ?? 0.95) * 100)} %. ` +
      (stopped ? `“skipped”: not run after a clear failure (success upper bound < ${ladder.clearly_failed_bound ?? 0.5}); ` +
        'its area (≤) carries the failed level\'s steps forward and is an upper bound.' : '');
    return [h('table', { class: 'result ladder', id: 'ladder-table' },
      h('caption', {}, `Ladder over ${ladder.axis}: mean steps per level [95 % CI]; area = mean normalised steps over the levels, best first`),
      h('thead', {}, h('tr', {}, head.map((c) => h('th', { scope: 'col' }, c)))), body),
    h('p', { class: 'muted' }, note)];
  }

  function ladderSection(job) {
    const ladder = job.result && job.result.ladder;
    if (!ladder) return [];
    const fig = plotFigure(plotUrl(job.id, 'ladder'),
      `Line chart of mean steps per ${ladder.axis} level for each candidate with 95 % confidence bands; hollow markers are skipped levels`,
      'Ladder.');
    fig.id = 'plot-ladder';
    return [h('h3', {}, `Ladder over ${ladder.axis}`), ...ladderTable(ladder), fig];
  }

  // The study's SVG artifacts, each captioned by `describe(name)`.
  function studyPlots(job, describe) {
    const plots = h('div', { id: 'study-plots' });
    api('GET', `/v1/jobs/${encodeURIComponent(job.id)}/artifacts`).then(({ data }) => {
      ((data && data.artifacts) || []).filter((a) => a.content_type === 'image/svg+xml').forEach((a) => plots.append(
        plotFigure(`/v1/artifacts/${encodeURIComponent(a.id)}`, describe(a.name), `${a.name}.`)));
    }).catch(() => {});
    return plots;
  }

  // A predictive-validity study (docs/learnability.md): per column (a level or the areas)
  // each predictor's Kendall τ-b with its CI against the trained agents, and its cost.
  function predictiveSection(job) {
    const r = job.result || {};
    const ci = (x) => (Array.isArray(x) ? `[${fixed(x[0], 2)}, ${fixed(x[1], 2)}]` : '—');
    const body = h('tbody');
    (r.columns || []).forEach((c) => Object.entries(c.predictors || {}).forEach(([name, p]) => body.append(
      h('tr', {}, h('td', {}, `${c.label} (${c.target})`), h('th', { scope: 'row' }, name),
        h('td', {}, fixed(p.tau, 2)), h('td', {}, ci(p.tau_ci95)), h('td', {}, fixed(p.cpu_s, 2))))));
    const head = ['Column', 'Predictor', 'τ-b', '95 % CI', 'CPU-s per reward'];
    const table = h('table', { class: 'result', id: 'study-table' },
      h('caption', {}, 'How well each predictor orders the rewards as trained agents do (bootstrap over rewards)'),
      h('thead', {}, h('tr', {}, head.map((c) => h('th', { scope: 'col' }, c)))), body);
    const plots = studyPlots(job, (name) => `${name}: the combined rule's predicted rank against the trained agents' rank`);
    return [h('h3', {}, 'Predictive validity'), table, plots];
  }

  // A study job: Kendall's τ-b between the MCTS and DQN orders per level and on the areas,
  // for each rollout policy, and the study's SVGs (artifacts).
  function studySection(job) {
    const r = job.result || {};
    if (r.study === 'predictive-validity') return predictiveSection(job);
    const ci = (t) => (Array.isArray(t.tau_orders_ci95) ? `[${fixed(t.tau_orders_ci95[0], 2)}, ${fixed(t.tau_orders_ci95[1], 2)}]` : '—');
    const order = (names) => (Array.isArray(names) ? names.join(' > ') : '—');
    const row = (rollout, what, t) => h('tr', {}, h('td', {}, rollout), h('th', { scope: 'row' }, what),
      h('td', {}, fixed(t.tau_orders, 2)), h('td', {}, ci(t)), h('td', {}, order(t.mcts_order)), h('td', {}, order(t.dqn_order)));
    const body = h('tbody');
    Object.entries(r.rollouts || {}).forEach(([rollout, side]) => {
      (side.per_level || []).forEach((t) => body.append(row(rollout, `${t.speed} m/s`, t)));
      if (side.areas) body.append(row(rollout, 'speed ladder areas', side.areas));
      if (side.budget_areas) body.append(row(rollout, 'budget vs training steps', side.budget_areas));
    });
    const head = ['Rollouts', 'Level', 'τ-b', '95 % CI', 'MCTS order', 'DQN order'];
    const table = h('table', { class: 'result', id: 'study-table' },
      h('caption', {}, 'Agreement of the MCTS order with the trained agents\' order (bootstrap over tracks and seeds)'),
      h('thead', {}, h('tr', {}, head.map((c) => h('th', { scope: 'col' }, c)))), body);
    const plots = studyPlots(job, (name) => `${name}: mean normalised steps per level, MCTS solid with a CI band, DQN dashed`);
    return [h('h3', {}, 'Ranking agreement'), table, plots];
  }

  function rankTable(result) {
    const head = ['Rank', 'Candidate', 'Mean steps', '95 % CI', 'Median', 'Success', 'Mean |d| (m)',
      'Mean |ψ| (rad)', 'Return', 'Episodes', 'vs next'];
    const row = (r, rank, sep) => h('tr', {},
      h('td', {}, rank), h('th', { scope: 'row' }, r.name),
      h('td', {}, fixed(r.mean_steps, 1)),
      h('td', {}, Array.isArray(r.ci95) ? `[${fixed(r.ci95[0], 1)}, ${fixed(r.ci95[1], 1)}]` : '—'),
      h('td', {}, fixed(r.median_steps, 1)),
      h('td', {}, typeof r.success_rate === 'number' ? `${Math.round(r.success_rate * 100)} %` : '—'),
      h('td', {}, fixed(r.mean_abs_d, 3)), h('td', {}, fixed(r.mean_abs_psi, 4)),
      h('td', {}, fixed(r.mean_return, 2)), h('td', {}, r.episodes ?? '—'), h('td', {}, sep));
    const ranking = result.ranking || [];
    const body = h('tbody', {}, ranking.map((r, i) => row(r, r.rank ?? i + 1,
      i === ranking.length - 1 ? '' : separationText(r))));
    const refs = (result.references || []).map((r) => row(r, 'ref', ''));
    if (refs.length) {
      body.append(h('tr', { class: 'refs-head' }, h('td', { colspan: head.length }, 'References (same tracks, not ranked)')));
      refs.forEach((r) => body.append(r));
    }
    // Beside the learnability table, say which question each one answers.
    const caption = result.predicted_learner_order
      ? 'Planner: what does a perfect-model search reach under each reward? Mean steps before leaving the lane, best first'
      : 'Ranking: mean steps before leaving the lane, best first';
    return h('table', { class: 'result', id: 'ranking-table' },
      h('caption', {}, caption),
      h('thead', {}, h('tr', {}, head.map((c) => h('th', { scope: 'col' }, c)))), body);
  }

  // The learnability axis (docs/learnability.md) of a rank job that asked for it: the
  // predicted learner order beside the planner's rank, with each candidate's effective horizon.
  function learnabilityTable(result) {
    const order = result.predicted_learner_order;
    if (!Array.isArray(order)) return [];
    const maxK = (result.learnability_config || {}).max_k;
    const horizon = (k) => (typeof maxK === 'number' && k > maxK ? `> ${maxK}` : `${k ?? '—'}`);
    const byName = {};
    (result.ranking || []).forEach((r) => { byName[r.name] = r; });
    const body = h('tbody', {}, order.map((name, i) => {
      const r = byName[name] || {};
      const l = r.learnability || {};
      const ci = Array.isArray(l.effective_horizon_ci95)
        ? ` [${horizon(l.effective_horizon_ci95[0])}, ${horizon(l.effective_horizon_ci95[1])}]` : '';
      const k1 = (l.greedy_fraction || {})['1'];
      return h('tr', {}, h('td', {}, i + 1), h('th', { scope: 'row' }, name), h('td', {}, r.rank ?? '—'),
        h('td', {}, `${horizon(l.effective_horizon)}${ci}`), h('td', {}, fixed(k1, 2)),
        h('td', {}, fixed(l.chance_fraction, 2)), h('td', {}, fixed(l.action_gap, 1)));
    }));
    const head = ['Predicted', 'Candidate', 'Planner rank', 'Effective horizon [95 % CI]', 'k = 1', 'Chance', 'Gap / se'];
    return [h('table', { class: 'result', id: 'learnability-table' },
      h('caption', {}, 'Learner: can a learner pick this reward up? Predicted learner order, with the effective horizon '
        + '(smallest lookahead k whose greedy choice the planner judges optimal)'),
      h('thead', {}, h('tr', {}, head.map((c) => h('th', { scope: 'col' }, c)))), body),
    h('p', { class: 'muted' }, `Predicted learner order: ${result.learner_order_rule || ''}`)];
  }

  function rankPlots(job) {
    const config = job.config || {};
    const tracks = config.tracks || {};
    const seed0 = Number(tracks.seed) || 0;
    const count = Math.max(1, Math.min(100, Number(tracks.count) || 1));
    const ranking = plotFigure(plotUrl(job.id, 'ranking'),
      'Bar chart of mean steps per candidate with 95 % confidence whiskers and reference lines', 'Ranking.');
    ranking.id = 'plot-ranking';

    const seedSelect = h('select', { id: 'traj-seed' });
    for (let i = 0; i < count; i++) seedSelect.append(h('option', { value: seed0 + i }, `seed ${seed0 + i}`));
    const traj = plotFigure(plotUrl(job.id, 'trajectories', { seed: seed0 }),
      'Map of the track with lane edges and every candidate\'s path; crosses mark points outside the lane',
      'Trajectories on one track.');
    traj.id = 'plot-trajectories';
    seedSelect.addEventListener('change', () => traj.setImage(plotUrl(job.id, 'trajectories', { seed: seedSelect.value })));

    const stepInput = h('input', { id: 'tree-step', type: 'number', min: 0, value: 0 });
    const tree = plotFigure(plotUrl(job.id, 'tree', { step: 0 }),
      'Search tree of the winning candidate at one decision; node size and shade show visit counts',
      'Search tree of the winner.');
    tree.id = 'plot-tree';
    const treeForm = h('form', { class: 'inline', onsubmit: (ev) => {
      ev.preventDefault();
      tree.setImage(plotUrl(job.id, 'tree', { step: stepInput.value, seed: seedSelect.value }));
    } }, h('label', {}, 'Decision step ', stepInput), h('button', { type: 'submit' }, 'Show tree'));

    return [h('h3', {}, 'Plots'), ranking,
      h('label', { class: 'inline' }, 'Track ', seedSelect), traj, treeForm, tree];
  }

  // Reward analysis (docs/analysis.md): the equivalence classes, each reward's bank τ and
  // the distance heatmap (the job's distance.svg artifact). `a` is a rank result's
  // "analysis" block or, for a compare job, the comparison itself; both name the classes.
  function analysisSection(job, a) {
    if (!a || !Array.isArray(a.classes)) return [];
    const tau = {};
    if (Array.isArray(a.bank_tau) && Array.isArray(a.rewards)) {
      a.rewards.forEach((n, i) => { tau[n] = a.bank_tau[i]; });
    } else {
      (a.rewards || []).forEach((r) => { if (r && r.name) tau[r.name] = r.bank_tau; });
    }
    const body = h('tbody', {}, a.classes.map((members, i) => h('tr', {},
      h('th', { scope: 'row' }, `${i + 1}`),
      h('td', {}, members.join(', ')),
      h('td', {}, members.map((m) => fixed(tau[m], 2)).join(', ')))));
    const table = h('table', { class: 'result', id: 'classes-table' },
      h('caption', {}, 'Equivalence classes: rewards certified to order every trajectory alike, with each one\'s bank τ'),
      h('thead', {}, h('tr', {}, ['Class', 'Rewards', 'Bank τ'].map((c) => h('th', { scope: 'col' }, c)))), body);
    const plots = h('div', { id: 'analysis-plots' });
    api('GET', `/v1/jobs/${encodeURIComponent(job.id)}/artifacts`).then(({ data }) => {
      ((data && data.artifacts) || []).filter((x) => x.name === 'distance.svg').forEach((x) => {
        const fig = plotFigure(`/v1/artifacts/${encodeURIComponent(x.id)}`,
          'Heatmap of the DARD/STARC distance between every pair of rewards; equivalence classes outlined',
          'Reward distance.');
        fig.id = 'plot-distance';
        plots.append(fig);
      });
    }).catch(() => {});
    return [h('h3', {}, 'Reward analysis'), table, plots];
  }

  function artifactList(id) {
    const list = h('ul', { class: 'artifacts' }, h('li', { class: 'muted' }, 'loading…'));
    api('GET', `/v1/jobs/${encodeURIComponent(id)}/artifacts`).then(({ data }) => {
      clear(list);
      const items = (data && data.artifacts) || [];
      if (items.length === 0) list.append(h('li', { class: 'muted' }, 'none'));
      items.forEach((a) => list.append(h('li', {},
        resourceLink(`/v1/artifacts/${encodeURIComponent(a.id)}`, a.name),
        ` — ${a.kind}, ${a.content_type}, ${a.size} bytes`)));
    }).catch((e) => {
      clear(list);
      list.append(h('li', { class: 'muted' }, `Could not list artifacts: ${describeError(e)}`));
    });
    return list;
  }

  function jobDetails(job) {
    const parts = [];
    if (job.state === 'failed' || job.state === 'cancelled') {
      const err = job.error || {};
      parts.push(h('p', { class: 'error-box', role: 'alert' },
        `${job.state === 'failed' ? 'Failed' : 'Cancelled'}: ${err.message || '(no message)'}${err.code ? ` (${err.code})` : ''}`));
    }
    const result = job.result;
    if (job.state === 'succeeded' && result) {
      if (job.kind === 'rank') {
        const easiest = result.ladder ? ' (the ladder\'s easiest level)' : '';
        parts.push(h('h3', {}, `Result${easiest}`), rankTable(result), ...learnabilityTable(result), ...failedList(result));
        parts.push(...ladderSection(job));
        parts.push(...rankPlots(job));
        parts.push(...analysisSection(job, result.analysis));
      } else if (job.kind === 'train') {
        parts.push(h('h3', {}, 'Learning curve'),
          plotFigure(plotUrl(job.id, 'curve'), 'Episode steps and return over training steps, raw and smoothed', 'Learning curve.'));
      } else if (job.kind === 'study') {
        parts.push(...studySection(job));
      } else if (job.kind === 'compare') {
        parts.push(...analysisSection(job, result));
      } else if (job.kind === 'mpc') {
        parts.push(h('h3', {}, 'MPC reference'),
          plotFigure(plotUrl(job.id, 'mpc'), 'Track with the MPC path, lateral offset and steering over time', 'MPC reference.'));
      }
      if (job.kind !== 'rank') {
        parts.push(h('details', {}, h('summary', {}, 'Result (JSON)'), h('pre', { class: 'json' }, JSON.stringify(result, null, 2))));
      }
    }
    const config = job.config || {};
    const names = (config.rewards || []).map((r) => r && r.name).filter(Boolean);
    if (names.length) {
      parts.push(h('h3', {}, 'Candidates'), h('ul', { class: 'candidates' }, names.map((n) => h('li', {}, n))));
    }
    parts.push(h('details', {}, h('summary', {}, 'Config (JSON)'), h('pre', { class: 'json' }, JSON.stringify(config, null, 2))));
    if (FINAL_STATES.has(job.state)) parts.push(h('h3', {}, 'Artifacts'), artifactList(job.id));
    return parts;
  }

  async function refreshJob(id) {
    const { data: job } = await api('GET', `/v1/jobs/${encodeURIComponent(id)}`);
    if (id !== jobView.id) return;
    $('job-heading').textContent = `Job ${job.id}`;
    const key = `${job.state}|${job.cancel_requested}`;
    if (key !== jobView.renderedKey) {
      const s = $('job-summary');
      clear(s);
      s.append(...summaryList(job));
      const b = $('job-body');
      clear(b);
      b.append(...jobDetails(job));
      if (jobView.renderedKey && FINAL_STATES.has(job.state)) announce(`Job ${job.id} ${job.state}.`);
      jobView.renderedKey = key;
    } else if (jobView.bar) {
      updateProgressBar(jobView.bar, job.state === 'succeeded' ? 1 : job.progress);
      $('job-eta').textContent = job.state === 'running' ? formatEta(job.eta_s) : '—';
    }
  }

  // ---------------------------------------------------------------- wiring

  function init() {
    takeTokenFromFragment();
    $('filter-state').addEventListener('change', pollNow);
    $('filter-kind').addEventListener('change', pollNow);
    $('jobs-more').addEventListener('click', () => { listLimit = Math.min(200, listLimit + 50); pollNow(); });
    const ta = $('spec-source');
    ta.addEventListener('input', () => {
      renderGutter(lastError ? lastError.line : 0);
      window.clearTimeout(validateTimer);
      validateTimer = window.setTimeout(validateSpec, VALIDATE_DEBOUNCE_MS);
    });
    ta.addEventListener('scroll', () => { $('spec-gutter').scrollTop = ta.scrollTop; });
    $('spec-goto').addEventListener('click', gotoError);
    $('spec-form').addEventListener('submit', submitRank);
    $('token-button').addEventListener('click', () => askToken(''));
    updateTokenButton();
    document.addEventListener('visibilitychange', () => { if (!document.hidden) pollNow(); });
    window.addEventListener('online', pollNow);
    window.addEventListener('hashchange', showRoute);
    validateSpec();
    showRoute();
  }

  init();
})();
