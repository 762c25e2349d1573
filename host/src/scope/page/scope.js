// The obsctl scope: rows from `obsctl log --scope` (Server-Sent Events) or inlined by
// `obsctl plot`, drawn with Chart.js. Rows keep the trajectory CSV's columns; values are
// the doubles the CSV holds. The page keeps at most MAX_ROWS rows and draws at most
// BUCKETS min/max pairs per line, so an hour costs what a minute does.
'use strict';
(function () {
  const MAX_ROWS = 120000;
  const BUCKETS = 500;
  const DRAW_EVERY_MS = 200;
  const COLORS = ['#1f77b4', '#d62728', '#2ca02c', '#ff7f0e', '#9467bd', '#8c564b', '#e377c2', '#17becf'];

  const params = new URLSearchParams(location.search);
  const token = params.get('token');
  const withToken = (path) => (token ? path + '?token=' + encodeURIComponent(token) : path);

  const S = {
    layout: null,
    col: {},          // column name -> index
    width: 0,
    rows: [],         // each: the CSV's values, then the modelled RC voltages
    // Where each run starts in rows: a RESET sends step 0 again, and each run has its own
    // time axis. The page shows one run, the latest unless the user picks another.
    segments: [0],
    segment: null,    // index into segments; null: follow the latest
    received: 0,      // rows this page got since it loaded
    skipped: 0,       // rows the server dropped for this page (display only)
    paused: false,
    zoom: null,       // [t0, t1] or null
    windowSeconds: 10,
    dirty: false,
    draws: 0,
    shown: { count: 0, firstStep: null, lastStep: null, lastT: null, firstIndex: 0, lastIndex: -1 },
    connected: false,
    ended: false,
    live: false,
    counters: null,
    rate: { frames: null, seconds: null, perSecond: 0 },
    charts: [],
    rc: [],           // per PWM channel: {index, lo, hi, v, lastT}
    replies: [],
  };

  const $ = (id) => document.getElementById(id);
  const setStatus = (text) => { $('status').textContent = text; };

  // ---- rows ----------------------------------------------------------------------------

  function setLayout(layout) {
    if (S.layout && S.layout.columns.join() === layout.columns.join()) return;  // a reconnect
    S.layout = layout;
    S.live = layout.live;
    S.width = layout.columns.length;
    S.col = {};
    layout.columns.forEach((c, i) => { S.col[c] = i; });
    S.rows = [];
    S.segments = [0];
    S.segment = null;
    S.rc = layout.pwm.filter((p) => p.signal in S.col).map((p) => ({
      pin: p.pin, signal: p.signal, index: S.col[p.signal], lo: p.atDuty0, hi: p.atDuty255, v: layout.rc.v0, lastT: null,
    }));
    buildCharts();
    $('commands').hidden = !(S.live && layout.commands);
  }

  // The firmware's map from a signal to its duty register, and the pin's high fraction:
  // OCR = d is high for d + 1 of 256 counts, d = 0 disconnects the pin.
  function dutyOf(ch, value) {
    const reg = Math.min(255, Math.max(0, Math.round((value - ch.lo) * 255 / (ch.hi - ch.lo))));
    return reg === 0 ? 0 : (reg + 1) / 256;
  }

  // The RC filter's exact response to a duty held since the previous row (the mean of the
  // PWM wave; its ripple, a few mV through the paper's filter, is not modelled).
  function addRow(row) {
    const t = row[2];
    const n = S.rows.length;
    if (n > 0 && row[1] <= S.rows[n - 1][1]) {  // step 0 again: the loop was reset
      S.segments.push(n);
      for (const ch of S.rc) { ch.v = S.layout.rc.v0; ch.lastT = null; }
    }
    const rc = S.layout.rc;
    for (const ch of S.rc) {
      const value = row[ch.index];
      if (ch.lastT !== null && t > ch.lastT && value !== null) {
        const target = ch.held * rc.vHigh;
        ch.v = target + (ch.v - target) * Math.exp(-(t - ch.lastT) / rc.tau);
      }
      ch.held = value === null ? 0 : dutyOf(ch, value);
      ch.lastT = t;
      row.push(ch.v);
    }
    S.rows.push(row);
  }

  function addRows(rows) {
    for (const r of rows) addRow(r);
    S.received += rows.length;
    if (S.rows.length > MAX_ROWS) {
      const cut = S.rows.length - MAX_ROWS + Math.floor(MAX_ROWS / 10);
      S.rows.splice(0, cut);
      S.segments = S.segments.map((i) => i - cut);
      while (S.segments.length > 1 && S.segments[1] <= 0) { S.segments.shift(); if (S.segment !== null) S.segment = Math.max(0, S.segment - 1); }
      S.segments[0] = 0;
    }
    updateSegments();
    S.dirty = true;
  }

  // ---- charts --------------------------------------------------------------------------

  function panel(title) {
    const div = document.createElement('div');
    div.className = 'panel';
    div.innerHTML = '<h2><span></span><span class="yscale">y <select><option>auto</option><option>fixed</option></select>' +
      ' <input type="number" step="any" disabled> .. <input type="number" step="any" disabled></span></h2>' +
      '<div class="plot"><canvas></canvas></div>';
    div.querySelector('h2 span').textContent = title;
    $('charts').appendChild(div);
    return div;
  }

  // Three significant digits, and 0 for a tick that is zero but for rounding.
  function tickLabel(value, index, ticks) {
    const step = ticks.length > 1 ? Math.abs(ticks[1].value - ticks[0].value) : Math.abs(value);
    if (Math.abs(value) < step * 1e-6) return '0';
    return Math.abs(value) < 1e-3 || Math.abs(value) >= 1e5 ? value.toExponential(2) : String(parseFloat(value.toPrecision(3)));
  }

  // series: [{label, value(row) -> number|null}]
  function addChart(title, unit, series) {
    const div = panel(title);
    const canvas = div.querySelector('canvas');
    const chart = new Chart(canvas.getContext('2d'), {
      type: 'line',
      data: {
        datasets: series.map((s, i) => ({
          label: s.label, data: [], borderColor: COLORS[i % COLORS.length], backgroundColor: COLORS[i % COLORS.length],
          borderWidth: 1.2, pointRadius: 0, spanGaps: false, parsing: false, normalized: true,
        })),
      },
      options: {
        animation: false, responsive: true, maintainAspectRatio: false, events: [],
        plugins: { legend: { labels: { boxWidth: 12 } }, tooltip: { enabled: false } },
        scales: {
          x: { type: 'linear', title: { display: true, text: 't (s)' }, ticks: { maxTicksLimit: 8 } },
          y: { title: { display: !!unit, text: unit }, ticks: { callback: tickLabel } },
        },
      },
    });
    const entry = { title, series, chart, div, fixed: null };
    const select = div.querySelector('select');
    const [lo, hi] = div.querySelectorAll('input');
    const apply = () => {
      if (select.value === 'fixed') {
        entry.fixed = [parseFloat(lo.value), parseFloat(hi.value)];
      } else {
        entry.fixed = null;
      }
      S.dirty = true;
      draw(true);
    };
    select.addEventListener('change', () => {
      const fixed = select.value === 'fixed';
      lo.disabled = hi.disabled = !fixed;
      if (fixed) {  // start from what is on screen
        lo.value = chart.scales.y.min.toPrecision(4);
        hi.value = chart.scales.y.max.toPrecision(4);
      }
      apply();
    });
    lo.addEventListener('change', apply);
    hi.addEventListener('change', apply);
    enableZoom(entry);
    S.charts.push(entry);
    return entry;
  }

  function enableZoom(entry) {
    const plot = entry.div.querySelector('.plot');
    let start = null;
    let band = null;
    const xOf = (ev) => ev.clientX - plot.getBoundingClientRect().left;
    plot.addEventListener('mousedown', (ev) => {
      start = xOf(ev);
      band = document.createElement('div');
      band.className = 'selection';
      plot.appendChild(band);
    });
    window.addEventListener('mousemove', (ev) => {
      if (start === null) return;
      const x = xOf(ev);
      band.style.left = Math.min(x, start) + 'px';
      band.style.width = Math.abs(x - start) + 'px';
    });
    window.addEventListener('mouseup', (ev) => {
      if (start === null) return;
      const end = xOf(ev);
      band.remove();
      const scale = entry.chart.scales.x;
      if (Math.abs(end - start) > 4) {
        const a = scale.getValueForPixel(Math.min(start, end));
        const b = scale.getValueForPixel(Math.max(start, end));
        setZoom([a, b]);
      }
      start = null;
    });
  }

  function setZoom(range) {
    S.zoom = range;
    $('zoom-reset').disabled = range === null;
    S.dirty = true;
    draw(true);
  }

  function buildCharts() {
    for (const c of S.charts) c.chart.destroy();
    S.charts = [];
    $('charts').innerHTML = '';
    const L = S.layout;
    const v = (name) => { const i = S.col[name]; return (r) => r[i]; };
    for (let i = 1; i <= L.n; ++i)
      addChart('x' + i + ' and its estimate', '', [{ label: 'x' + i, value: v('x' + i) }, { label: 'xhat' + i, value: v('xhat' + i) }]);
    const err = [];
    for (let i = 1; i <= L.n; ++i) {
      const x = S.col['x' + i], xh = S.col['xhat' + i];
      err.push({ label: 'x' + i + ' - xhat' + i, value: (r) => (r[x] === null || r[xh] === null ? null : r[x] - r[xh]) });
    }
    addChart('estimation error', '', err);
    const u = [];
    for (let i = 1; i <= L.m; ++i) u.push({ label: 'u' + i, value: v('u' + i) });
    addChart('control u', '', u);
    const y = [];
    for (let i = 1; i <= L.p; ++i) y.push({ label: 'y' + i, value: v('y' + i) });
    addChart('output y', '', y);
    if (S.rc.length > 0) {
      addChart('RC filter outputs, modelled from the rows (tau ' + L.rc.tau.toPrecision(3) + ' s)', 'V',
        S.rc.map((ch, k) => ({ label: ch.pin + ' (' + ch.signal + ')', value: (r) => r[S.width + k] })));
    } else {
      const div = document.createElement('div');
      div.className = 'panel note';
      div.textContent = 'RC filter outputs: no PWM map (give --firmware firmware.json)';
      $('charts').appendChild(div);
    }
  }

  function updateSegments() {
    const select = $('segment');
    if (S.segments.length === select.options.length) return;
    $('segment-choice').hidden = S.segments.length < 2;
    select.innerHTML = '';
    S.segments.forEach((start, k) => {
      const o = document.createElement('option');
      o.value = String(k);
      o.textContent = (k + 1) + (k === 0 ? '' : ' (after a reset)') + (k === S.segments.length - 1 ? ', latest' : '');
      select.appendChild(o);
    });
    select.value = String(S.segment === null ? S.segments.length - 1 : S.segment);
  }

  // The rows of the run shown: [first, end).
  function segmentBounds() {
    const k = S.segment === null ? S.segments.length - 1 : S.segment;
    return [S.segments[k], k + 1 < S.segments.length ? S.segments[k + 1] : S.rows.length];
  }

  // The first row index of the run shown with t >= t0 (a run's rows are in time order).
  function lowerBound(t0) {
    let [lo, hi] = segmentBounds();
    while (lo < hi) {
      const mid = (lo + hi) >> 1;
      if (S.rows[mid][2] < t0) lo = mid + 1; else hi = mid;
    }
    return lo;
  }

  function visibleRange() {
    const [first, end] = segmentBounds();
    if (end <= first) return [0, -1, 0, 1];
    let t0, t1;
    if (S.zoom) {
      [t0, t1] = S.zoom;
    } else {
      t1 = S.rows[end - 1][2];
      // A run younger than the window starts at its first row, not before it.
      t0 = S.windowSeconds === 'all' ? S.rows[first][2] : Math.max(S.rows[first][2], t1 - S.windowSeconds);
    }
    const i0 = lowerBound(t0);
    const i1 = lowerBound(t1 + 1e-12) - 1;
    return [i0, i1, t0, t1];
  }

  // Min and max of each bucket of rows, in time order: every peak stays visible.
  function decimate(i0, i1, value) {
    const out = [];
    const count = i1 - i0 + 1;
    if (count <= 0) return out;
    if (count <= 2 * BUCKETS) {
      for (let i = i0; i <= i1; ++i) out.push({ x: S.rows[i][2], y: value(S.rows[i]) });
      return out;
    }
    const per = count / BUCKETS;
    for (let b = 0; b < BUCKETS; ++b) {
      const a = i0 + Math.floor(b * per), e = Math.min(i1, i0 + Math.floor((b + 1) * per) - 1);
      let lo = a, hi = a;
      for (let i = a; i <= e; ++i) {
        const y = value(S.rows[i]);
        if (y === null) continue;
        if (value(S.rows[lo]) === null || y < value(S.rows[lo])) lo = i;
        if (value(S.rows[hi]) === null || y > value(S.rows[hi])) hi = i;
      }
      for (const i of lo <= hi ? [lo, hi] : [hi, lo]) out.push({ x: S.rows[i][2], y: value(S.rows[i]) });
    }
    return out;
  }

  function draw(force) {
    if ((S.paused && !force) || !S.layout || (!S.dirty && !force)) return;
    S.dirty = false;
    const [i0, i1, t0, t1] = visibleRange();
    for (const c of S.charts) {
      c.series.forEach((s, k) => { c.chart.data.datasets[k].data = decimate(i0, i1, s.value); });
      c.chart.options.scales.x.min = t0;
      c.chart.options.scales.x.max = t1 > t0 ? t1 : t0 + 1;
      c.chart.options.scales.y.min = c.fixed ? c.fixed[0] : undefined;
      c.chart.options.scales.y.max = c.fixed ? c.fixed[1] : undefined;
      c.chart.update('none');
    }
    S.draws += 1;
    S.shown = {
      count: Math.max(0, i1 - i0 + 1),
      firstStep: i1 >= i0 ? S.rows[i0][1] : null,
      lastStep: i1 >= i0 ? S.rows[i1][1] : null,
      lastT: i1 >= i0 ? S.rows[i1][2] : null,
      firstIndex: i0, lastIndex: i1,
    };
    showCounters();
  }

  // ---- counters and controls ---------------------------------------------------------

  function showCounters() {
    const c = S.counters;
    const parts = [];
    const item = (name, value) => parts.push('<span>' + name + ' <b>' + value + '</b></span>');
    item('rows received', S.received);
    item('shown', S.shown.count);
    if (c) {
      item('frames/s', S.rate.perSecond.toFixed(1));
      item('samples', c.samples);
      item('drops', c.drops);
      item('CRC errors', c.crcErrors);
      item('overruns', c.overruns);
      item('seq gaps', c.seqGaps);
      item('display rows skipped', S.skipped);
    } else if (S.rows.length > 0) {
      const last = S.rows[S.rows.length - 1];
      item('drops', last[S.col.dropped]);
      item('overruns', last[S.col.overruns]);
    }
    $('counters').innerHTML = parts.join('');
  }

  function onCounters(c) {
    // frames/s over about a second of counters events
    if (S.rate.seconds === null || c.seconds - S.rate.seconds >= 1) {
      if (S.rate.seconds !== null && c.seconds > S.rate.seconds)
        S.rate.perSecond = (c.frames - S.rate.frames) / (c.seconds - S.rate.seconds);
      S.rate.frames = c.frames;
      S.rate.seconds = c.seconds;
    }
    S.counters = c;
    S.skipped = c.displaySkipped;
    if (!S.paused) showCounters();
  }

  function shownRows() {
    const [i0, i1] = visibleRange();
    const out = [];
    for (let i = i0; i <= i1; ++i) out.push(S.rows[i].slice(0, S.width));
    return out;
  }

  function shownCsv() {
    const lines = [S.layout.columns.join(',')];
    for (const r of shownRows()) lines.push(r.map((x) => (x === null ? '' : String(x))).join(','));
    return lines.join('\n') + '\n';
  }

  async function sendCommand(text) {
    $('reply').textContent = text + ' -> ...';
    let shown;
    try {
      const res = await fetch(withToken('command'), {
        method: 'POST', headers: { 'X-Obsctl-Scope': '1', 'Content-Type': 'text/plain' }, body: text,
      });
      const r = await res.json();
      shown = r.command + ' -> ' + r.reply;
      S.replies.push(r);
    } catch (e) {
      shown = text + ' -> not sent (' + e + ')';
      S.replies.push({ command: text, reply: String(e), sent: false });
    }
    $('reply').textContent = shown;
    return S.replies[S.replies.length - 1];
  }

  function wireControls() {
    $('pause').addEventListener('click', () => {
      S.paused = !S.paused;
      $('pause').textContent = S.paused ? 'Resume' : 'Pause';
      if (!S.paused) draw(true);
      updateStatus();
    });
    $('window').addEventListener('change', () => {
      const v = $('window').value;
      S.windowSeconds = v === 'all' ? 'all' : parseFloat(v);
      S.dirty = true;
      draw(true);
    });
    $('zoom-reset').addEventListener('click', () => setZoom(null));
    $('segment').addEventListener('change', () => {
      const k = parseInt($('segment').value, 10);
      S.segment = k === S.segments.length - 1 ? null : k;
      setZoom(null);
    });
    $('download').addEventListener('click', () => {
      const url = URL.createObjectURL(new Blob([shownCsv()], { type: 'text/csv' }));
      const a = document.createElement('a');
      a.href = url;
      a.download = 'obsctl-scope.csv';
      document.body.appendChild(a);
      a.click();
      a.remove();
      setTimeout(() => URL.revokeObjectURL(url), 1000);
    });
    for (const b of document.querySelectorAll('[data-command]'))
      b.addEventListener('click', () => sendCommand(b.dataset.command));
    $('set-scenario').addEventListener('click', () => sendCommand('scenario=' + $('scenario').value));
    $('set-decimation').addEventListener('click', () => sendCommand('decimation=' + $('decimation').value));
  }

  function updateStatus() {
    const what = S.ended ? 'session ended' : S.live ? (S.connected ? 'live' : 'reconnecting') : 'offline';
    setStatus(what + (S.paused ? ', paused' : ''));
  }

  // ---- sources -------------------------------------------------------------------------

  function connect() {
    const es = new EventSource(withToken('events'));
    es.addEventListener('open', () => { S.connected = true; updateStatus(); });
    es.addEventListener('error', () => { S.connected = false; updateStatus(); });
    es.addEventListener('layout', (ev) => { setLayout(JSON.parse(ev.data)); updateStatus(); });
    es.addEventListener('rows', (ev) => { addRows(JSON.parse(ev.data).rows); });
    es.addEventListener('counters', (ev) => onCounters(JSON.parse(ev.data)));
    es.addEventListener('end', () => {
      es.close();
      S.ended = true;
      S.connected = false;
      S.dirty = true;
      draw(false);
      updateStatus();
    });
  }

  function start() {
    wireControls();
    const embedded = document.getElementById('obsctl-run');
    if (embedded) {
      const run = JSON.parse(embedded.textContent);
      $('source').textContent = run.name;
      document.title = 'obsctl plot: ' + run.name;
      setLayout(run.layout);
      addRows(run.rows.rows);
      S.windowSeconds = 'all';
      $('window').value = 'all';
      updateStatus();
      draw(true);
    } else {
      $('source').textContent = location.host;
      connect();
      setInterval(() => draw(false), DRAW_EVERY_MS);
    }
  }

  // What tests and users' scripts may read.
  window.obsctlScope = {
    state: () => ({
      received: S.received, kept: S.rows.length, shown: S.shown, paused: S.paused, draws: S.draws,
      connected: S.connected, ended: S.ended, live: S.live, counters: S.counters, replies: S.replies,
      segments: S.segments.length, zoom: S.zoom,
      columns: S.layout ? S.layout.columns : [], charts: S.charts.map((c) => c.title),
    }),
    rows: () => S.rows.map((r) => r.slice(0, S.width)),
    shownRows, shownCsv, sendCommand,
  };

  if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', start); else start();
})();
