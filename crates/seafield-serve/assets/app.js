// seafield serve: the page. Plain JavaScript, no library, nothing fetched but this server's
// API. The scenario is a JSON document in the format of a .json scenario file (positions
// [x, y] in Nm, x east, y north); every change re-plans it with POST /api/plan.
'use strict';

const S = {
  doc: null,        // the scenario document
  name: '',
  charts: [],       // names of the served charts
  report: null,     // the last report
  stale: false,     // the last plan was refused: the route shown is an older one
  chart: null,      // {obstacles, region} of the served charts for the scenario
  field: null,      // the sampled potential
  grat: null,       // graticule polylines in the plane
  view: null,       // {min: [x, y], max: [x, y]}, Nm
  t: 0,             // replay time, s
  playing: false,
  selected: null,   // selected vessel index
  inflight: false,
  pending: false,
  plans: 0,
  lastMs: 0,
};

const svg = document.getElementById('map');
const $ = (id) => document.getElementById(id);

// ---- the API ----

async function api(path, body) {
  const init = body === undefined ? {} : {
    method: 'POST',
    headers: {'content-type': 'application/json'},
    body: JSON.stringify(body),
  };
  const r = await fetch(path, init);
  let j = null;
  try { j = await r.json(); } catch (_) { j = {error: r.status + ' ' + r.statusText}; }
  return {ok: r.ok, status: r.status, body: j};
}

function schedulePlan() {
  if (S.inflight) { S.pending = true; return; }
  plan();
}

async function plan() {
  S.inflight = true;
  S.pending = false;
  const t0 = performance.now();
  let answer;
  try {
    answer = await api('/api/plan', S.doc);
  } catch (e) {
    answer = {ok: false, status: 0, body: {error: 'the server does not answer: ' + e}};
  }
  S.lastMs = performance.now() - t0;
  S.inflight = false;
  if (answer.ok) {
    S.report = answer.body;
    S.stale = false;
    S.plans += 1;
    showError(null);
    if (S.t > S.report.duration_s) S.t = S.report.duration_s;
  } else {
    S.stale = true;
    showError(answer.body);
  }
  if (S.pending) { schedulePlan(); }
  else if (answer.ok && $('show-field').checked) { loadField(); }
  render();
  renderPanel();
}

async function loadChart() {
  if (!S.charts.length) return;
  const a = await api('/api/chart', S.doc);
  if (a.ok) { S.chart = a.body; render(); }
}

// The part of the plane the map shows (wider than S.view on one axis).
function visibleBox() {
  const T = transform();
  const a = T.inv(0, T.h), b = T.inv(T.w, 0);
  return {min: a, max: b};
}

async function loadField() {
  if (!S.view) return;
  const v = visibleBox();
  const a = await api('/api/field', {scenario: S.doc, min: v.min, max: v.max, cells: 12000});
  if (a.ok) { S.field = a.body; render(); }
}

function showError(e) {
  document.querySelectorAll('[data-err-for]').forEach((d) => { d.textContent = ''; });
  document.querySelectorAll('input.bad, select.bad').forEach((i) => i.classList.remove('bad'));
  $('error').textContent = '';
  if (!e) return;
  const slot = e.field && document.querySelector(`[data-err-for="${e.field}"]`);
  if (slot) {
    slot.textContent = e.error;
    const input = document.querySelector(`[data-field="${e.field}"]`);
    if (input) input.classList.add('bad');
  } else {
    $('error').textContent = e.error;
  }
}

// ---- the scenario document ----

function getPath(path) {
  return path.split('.').reduce((o, k) => (o == null ? undefined : o[k]), S.doc);
}

function setPath(path, value) {
  const keys = path.split('.');
  let o = S.doc;
  for (const k of keys.slice(0, -1)) { if (o[k] == null) o[k] = {}; o = o[k]; }
  const last = keys[keys.length - 1];
  if (value === undefined) delete o[last]; else o[last] = value;
}

function safety() { return (S.doc.planner && S.doc.planner.safety_distance) || 0; }

function moveBy(target, dx, dy) {
  const add = (p) => { p[0] += dx; p[1] += dy; };
  if (target.kind === 'start') add(S.doc.ship.position);
  else if (target.kind === 'goal') add(S.doc.goal.position);
  else if (target.kind === 'vessel') add(S.doc.vessels[target.i].position);
  else if (target.kind === 'obstacle') {
    const o = S.doc.obstacles[target.i];
    if (o.center) add(o.center);
    (o.vertices || []).forEach(add);
    (o.holes || []).forEach((h) => h.forEach(add));
    (o.points || []).forEach(add);
  }
}

// ---- the view: Nm <-> pixels ----

function size() {
  const r = svg.getBoundingClientRect();
  return {w: Math.max(r.width, 100), h: Math.max(r.height, 100)};
}

function transform() {
  const {w, h} = size();
  const v = S.view;
  const vw = v.max[0] - v.min[0], vh = v.max[1] - v.min[1];
  const k = Math.min(w / vw, h / vh);
  const ox = (w - vw * k) / 2, oy = (h - vh * k) / 2;
  return {
    k, w, h,
    X: (x) => ox + (x - v.min[0]) * k,
    Y: (y) => oy + (v.max[1] - y) * k,
    inv: (px, py) => [v.min[0] + (px - ox) / k, v.max[1] - (py - oy) / k],
  };
}

function vesselAt(v, t) {
  const c = v.course * Math.PI / 180, d = v.speed * t / 3600;
  return [v.position[0] + d * Math.sin(c), v.position[1] + d * Math.cos(c)];
}

function fitView() {
  const xs = [], ys = [];
  const add = (p, r = 0) => { xs.push(p[0] - r, p[0] + r); ys.push(p[1] - r, p[1] + r); };
  const d = S.doc, sd = safety();
  add(d.ship.position, sd);
  add(d.goal.position, sd);
  for (const o of d.obstacles || []) {
    if (o.center) add(o.center, o.radius + sd);
    for (const p of o.vertices || o.points || []) add(p, sd);
  }
  const dur = S.report ? S.report.duration_s : 0;
  for (const v of d.vessels || []) { add(v.position, sd); add(vesselAt(v, dur), sd); }
  if (S.report) for (const p of S.report.points) add([p.x, p.y]);
  let x0 = Math.min(...xs), x1 = Math.max(...xs), y0 = Math.min(...ys), y1 = Math.max(...ys);
  const m = Math.max(x1 - x0, y1 - y0, 1) * 0.06;
  S.view = {min: [x0 - m, y0 - m], max: [x1 + m, y1 + m]};
  S.field = null;
  loadGraticule();
  if ($('show-field').checked) loadField();
}

// ---- the graticule (geographic scenarios), through POST /api/project ----

const STEPS_MIN = [0.5, 1, 2, 5, 10, 15, 20, 30, 60, 120, 300, 600];

function dm(value, pos, neg) {
  const hemi = value < 0 ? neg : pos;
  const total = Math.round(Math.abs(value) * 120) / 2;
  const deg = Math.floor(total / 60), min = total - deg * 60;
  return min === 0 ? `${deg}°${hemi}` : `${deg}°${min.toFixed(min % 1 ? 1 : 0).padStart(2, '0')}′${hemi}`;
}

async function loadGraticule() {
  S.grat = null;
  const f = S.doc.frame;
  if (!f || !S.view) return;
  const v = visibleBox(), edge = [];
  for (let i = 0; i <= 16; i++) {
    const a = v.min[0] + (v.max[0] - v.min[0]) * i / 16, b = v.min[1] + (v.max[1] - v.min[1]) * i / 16;
    edge.push([a, v.min[1]], [a, v.max[1]], [v.min[0], b], [v.max[0], b]);
  }
  const g = await api('/api/project', {origin: f.origin, to_geo: edge});
  if (!g.ok) return;
  const lats = g.body.to_geo.map((p) => p[0]), lons = g.body.to_geo.map((p) => p[1]);
  const lat0 = Math.min(...lats), lat1 = Math.max(...lats), lon0 = Math.min(...lons), lon1 = Math.max(...lons);
  const span = Math.min(lat1 - lat0, lon1 - lon0) * 60;
  const step = (STEPS_MIN.find((s) => span / s <= 6) || 600) / 60;
  const lines = [], query = [];
  const N = 40;
  for (let lat = Math.ceil(lat0 / step) * step; lat <= lat1; lat += step) {
    const pts = [];
    for (let i = 0; i <= N; i++) pts.push([lat, lon0 + (lon1 - lon0) * i / N]);
    lines.push({label: dm(lat, 'N', 'S'), parallel: true, from: query.length, n: pts.length});
    query.push(...pts);
  }
  for (let lon = Math.ceil(lon0 / step) * step; lon <= lon1; lon += step) {
    const pts = [];
    for (let i = 0; i <= N; i++) pts.push([lat0 + (lat1 - lat0) * i / N, lon]);
    lines.push({label: dm(lon, 'E', 'W'), parallel: false, from: query.length, n: pts.length});
    query.push(...pts);
  }
  const l = await api('/api/project', {origin: f.origin, to_local: query});
  if (!l.ok) return;
  S.grat = lines.map((line) => ({...line, points: l.body.to_local.slice(line.from, line.from + line.n)}));
  render();
}

// ---- drawing ----

function esc(s) {
  return String(s).replace(/[&<>"]/g, (c) => ({'&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;'}[c]));
}

function fmt(x, d = 2) { return x == null ? '–' : Number(x).toFixed(d); }

function duration(s) {
  if (s == null) return '–';
  s = Math.round(s);
  const h = Math.floor(s / 3600), m = Math.floor(s / 60) % 60, sec = s % 60;
  return h ? `${h} h ${String(m).padStart(2, '0')} min` : m ? `${m} min ${String(sec).padStart(2, '0')} s` : `${sec} s`;
}

function pathOf(points, T, close) {
  if (!points.length) return '';
  return points.map((p, i) => `${i ? 'L' : 'M'}${T.X(p[0]).toFixed(1)},${T.Y(p[1]).toFixed(1)}`).join('') + (close ? 'Z' : '');
}

function obstaclePath(o, T) {
  if (o.center) return null;
  if (o.points) return pathOf(o.points, T, false);
  return [o.vertices, ...(o.holes || [])].map((r) => pathOf(r, T, true)).join('');
}

function ownAt(t) {
  const pts = S.report ? S.report.points : [];
  if (!pts.length) return null;
  if (t <= pts[0].t) return pts[0];
  for (let i = 1; i < pts.length; i++) {
    if (pts[i].t >= t) {
      const a = pts[i - 1], b = pts[i], u = (t - a.t) / Math.max(b.t - a.t, 1e-9);
      return {x: a.x + (b.x - a.x) * u, y: a.y + (b.y - a.y) * u, course: b.course};
    }
  }
  return pts[pts.length - 1];
}

function niceStep(x) {
  const p = Math.pow(10, Math.floor(Math.log10(x)));
  for (const m of [1, 2, 5, 10]) if (m * p >= x) return m * p;
  return 10 * p;
}

// The largest 1, 2 or 5 × 10^n not above x.
function niceBelow(x) {
  const p = Math.pow(10, Math.floor(Math.log10(x)));
  return [5, 2, 1].map((m) => m * p).find((v) => v <= x) || p;
}

function shipShape(x, y, course, len) {
  const c = course * Math.PI / 180, s = Math.sin(c), k = Math.cos(c);
  const pt = (f, r) => `${(x + f * s * len + r * k * len).toFixed(1)},${(y - f * k * len + r * s * len).toFixed(1)}`;
  return `${pt(1, 0)} ${pt(-0.6, 0.45)} ${pt(-0.35, 0)} ${pt(-0.6, -0.45)}`;
}

function fieldImage(T) {
  const f = S.field;
  const vals = f.potential.filter((u) => u != null && u > 0);
  if (!vals.length) return '';
  const lo = Math.log(Math.min(...vals)), hi = Math.log(Math.max(...vals));
  const c = document.createElement('canvas');
  c.width = f.nx; c.height = f.ny;
  const ctx = c.getContext('2d');
  const img = ctx.createImageData(f.nx, f.ny);
  for (let j = 0; j < f.ny; j++) {
    for (let i = 0; i < f.nx; i++) {
      const u = f.potential[j * f.nx + i];
      const o = ((f.ny - 1 - j) * f.nx + i) * 4;
      if (u == null) { img.data.set([58, 63, 75, 150], o); continue; }
      const t = hi > lo ? (Math.log(Math.max(u, 1e-12)) - lo) / (hi - lo) : 0;
      // from pale yellow (low) to deep red (high)
      img.data.set([255, Math.round(245 - 190 * t), Math.round(200 - 180 * t), Math.round(60 + 120 * t)], o);
    }
  }
  ctx.putImageData(img, 0, 0);
  const x = T.X(f.min[0]), y = T.Y(f.max[1]);
  const w = T.X(f.max[0]) - x, h = T.Y(f.min[1]) - y;
  return `<image href="${c.toDataURL()}" x="${x}" y="${y}" width="${w}" height="${h}" preserveAspectRatio="none" style="image-rendering:pixelated"/>`;
}

function render() {
  if (!S.doc || !S.view) return;
  const T = transform(), k = T.k, sd = safety(), d = S.doc;
  const out = [];
  out.push(`<rect class="${d.frame ? 'water' : 'plane'}" x="0" y="0" width="${T.w}" height="${T.h}"/>`);
  if (S.field && $('show-field').checked) out.push(fieldImage(T));
  // graticule
  if (S.grat) {
    for (const g of S.grat) {
      out.push(`<path class="grat" d="${pathOf(g.points, T, false)}"/>`);
      const p = g.points.find((q) => { const x = T.X(q[0]), y = T.Y(q[1]); return x >= 2 && x <= T.w - 40 && y >= 12 && y <= T.h - 4; });
      if (p) out.push(`<text class="grat-label" x="${T.X(p[0]) + 3}" y="${T.Y(p[1]) - 3}">${g.label}</text>`);
    }
  }
  // the served charts' land and their region
  if (S.chart && S.chart.obstacles.length) {
    for (const o of S.chart.obstacles) {
      const p = obstaclePath(o, T);
      if (p) out.push(`<path class="ring-edge" d="${p}" stroke-width="${2 * sd * k}"/>`);
    }
    for (const o of S.chart.obstacles) {
      const p = obstaclePath(o, T);
      out.push(p ? `<path class="land" fill-rule="evenodd" d="${p}"/>`
        : `<circle class="land" cx="${T.X(o.center[0])}" cy="${T.Y(o.center[1])}" r="${Math.max(o.radius * k, 1.5)}"/>`);
    }
    const r = S.chart.region;
    if (r) out.push(`<rect class="fence" x="${T.X(r.min[0])}" y="${T.Y(r.max[1])}" width="${(r.max[0] - r.min[0]) * k}" height="${(r.max[1] - r.min[1]) * k}"/>`);
  }
  // safety rings, then obstacles
  (d.obstacles || []).forEach((o) => {
    if (o.center) out.push(`<circle class="ring" cx="${T.X(o.center[0])}" cy="${T.Y(o.center[1])}" r="${(o.radius + sd) * k}"/>`);
    else out.push(`<path class="ring-edge" d="${obstaclePath(o, T)}" stroke-width="${2 * sd * k}"/>`);
  });
  (d.obstacles || []).forEach((o, i) => {
    const p = obstaclePath(o, T);
    const attr = `class="obstacle" data-drag="obstacle:${i}"`;
    out.push(p ? `<path ${attr} fill-rule="evenodd" d="${p}"${o.points ? ' style="fill:none;stroke-width:3"' : ''}/>`
      : `<circle ${attr} cx="${T.X(o.center[0])}" cy="${T.Y(o.center[1])}" r="${Math.max(o.radius * k, 2)}"/>`);
  });
  // the route with its time ticks
  const rep = S.report;
  if (rep && rep.points.length) {
    const pts = rep.points.map((p) => [p.x, p.y]);
    out.push(`<path id="route" class="route${S.stale ? ' stale' : ''}" data-points="${pts.length}" d="${pathOf(pts, T, false)}"/>`);
    const every = niceStep(Math.max(rep.duration_s / 12, 60) / 60) * 60;
    for (let t = every; t < rep.duration_s; t += every) {
      const p = ownAt(t), c = (p.course || 0) * Math.PI / 180;
      const x = T.X(p.x), y = T.Y(p.y), nx = Math.cos(c) * 5, ny = Math.sin(c) * 5;
      out.push(`<line class="tick" x1="${x - nx}" y1="${y - ny}" x2="${x + nx}" y2="${y + ny}"/>`);
      out.push(`<text class="tick-label" x="${x + nx + 2}" y="${y + ny + 3}">${Math.round(t / 60)}′</text>`);
    }
    for (const e of rep.escape_points || []) out.push(`<circle class="escape" cx="${T.X(e.x)}" cy="${T.Y(e.y)}" r="5"><title>escape (${esc(e.strategy)})</title></circle>`);
  }
  // vessels: tracks over the voyage with ticks, CPA marks, and where they are at t
  const dur = rep ? rep.duration_s : 0;
  (d.vessels || []).forEach((v, i) => {
    const a = vesselAt(v, 0), b = vesselAt(v, dur);
    out.push(`<line class="vessel-track" x1="${T.X(a[0])}" y1="${T.Y(a[1])}" x2="${T.X(b[0])}" y2="${T.Y(b[1])}"/>`);
    const every = niceStep(Math.max(dur / 12, 60) / 60) * 60;
    for (let t = every; t < dur; t += every) {
      const p = vesselAt(v, t);
      out.push(`<circle class="vessel-tick" cx="${T.X(p[0])}" cy="${T.Y(p[1])}" r="1.8"/>`);
    }
    const e = rep && (rep.encounters || []).find((x) => x.vessel === i);
    if (e) {
      const o = ownAt(e.tcpa_s), p = vesselAt(v, e.tcpa_s);
      if (o) {
        out.push(`<line class="cpa" x1="${T.X(o.x)}" y1="${T.Y(o.y)}" x2="${T.X(p[0])}" y2="${T.Y(p[1])}"/>`);
        out.push(`<circle class="cpa-mark" cx="${T.X(p[0])}" cy="${T.Y(p[1])}" r="3"/><circle class="cpa-mark" cx="${T.X(o.x)}" cy="${T.Y(o.y)}" r="3"/>`);
        out.push(`<text class="cpa-label" x="${(T.X(o.x) + T.X(p[0])) / 2 + 4}" y="${(T.Y(o.y) + T.Y(p[1])) / 2}">CPA ${fmt(e.dcpa_nm)} Nm</text>`);
      }
    }
    const p = vesselAt(v, S.t), r = (v.radius || 0) + sd;
    out.push(`<circle class="vessel-ring" cx="${T.X(p[0])}" cy="${T.Y(p[1])}" r="${r * k}"/>`);
    out.push(`<polygon class="vessel${S.selected === i ? ' selected' : ''}" data-drag="vessel:${i}" points="${shipShape(T.X(p[0]), T.Y(p[1]), v.course, 11)}"><title>vessels[${i}]</title></polygon>`);
    out.push(`<text class="vessel-label" x="${T.X(p[0]) + 9}" y="${T.Y(p[1]) - 7}">#${i}</text>`);
  });
  // own ship at t
  const own = ownAt(S.t);
  if (own) {
    out.push(`<circle class="own-ring" cx="${T.X(own.x)}" cy="${T.Y(own.y)}" r="${sd * k}"/>`);
    out.push(`<polygon id="own" class="own" points="${shipShape(T.X(own.x), T.Y(own.y), own.course || d.ship.course, 12)}"/>`);
  }
  // start and goal
  const s = d.ship.position, g = d.goal.position;
  out.push(`<circle class="goal-radius" cx="${T.X(g[0])}" cy="${T.Y(g[1])}" r="${(d.goal.radius || 0) * k}"/>`);
  out.push(`<circle id="start" class="start" data-drag="start" cx="${T.X(s[0])}" cy="${T.Y(s[1])}" r="7"><title>start</title></circle>`);
  out.push(`<rect id="goal" class="goal" data-drag="goal" x="${T.X(g[0]) - 7}" y="${T.Y(g[1]) - 7}" width="14" height="14" transform="rotate(45 ${T.X(g[0])} ${T.Y(g[1])})"><title>goal</title></rect>`);
  // scale bar (Nm)
  const nm = niceBelow((T.w / 4) / k), px = nm * k;
  out.push(`<g class="scale"><rect class="scale-back" x="8" y="${T.h - 56}" width="${px + 16}" height="30"/><rect x="16" y="${T.h - 36}" width="${px}" height="4"/><text x="16" y="${T.h - 41}">${nm} Nm</text></g>`);
  svg.innerHTML = out.join('');
  svg.dataset.plans = String(S.plans);
  $('status-line').textContent = rep
    ? `${rep.status}${S.stale ? ' (the last change was refused: see the panel)' : ''} · planned in ${Math.round(S.lastMs)} ms (round trip)`
    : 'planning…';
}

// ---- the panel ----

function renderPanel() {
  const r = S.report;
  const dl = [];
  const row = (k, v) => dl.push(`<dt>${k}</dt><dd>${v}</dd>`);
  if (r) {
    row('status', esc(r.status) + (r.reason ? `: ${esc(r.reason)}` : ''));
    row('steps', r.steps);
    row('duration', duration(r.duration_s));
    row('length', `${fmt(r.path_length_nm)} Nm` + (r.shortest_safe_length_nm ? ` (shortest safe ${fmt(r.shortest_safe_length_nm)})` : ''));
    row('least clearance', r.min_clearance_nm == null ? 'no obstacles' : `${fmt(r.min_clearance_nm, 3)} Nm (obstacles[${r.min_clearance_obstacle}]; safety ${r.safety_distance_nm} Nm)`);
    row('escapes', r.escapes);
    if ((r.vessel_breaches || []).length) row('vessel breaches', `<b>${r.vessel_breaches.length} steps</b>`);
  }
  $('summary').innerHTML = dl.join('');
  const enc = r ? r.encounters || [] : [];
  $('encounters').innerHTML = enc.length ? '<tr><th>#</th><th>encounter</th><th>rule</th><th>DCPA</th><th></th></tr>' + enc.map((e) =>
    `<tr class="vessel-row${S.selected === e.vessel ? ' selected' : ''}" data-vessel="${e.vessel}"><td>${e.vessel}</td><td>${esc(e.encounter.replace(/_/g, ' '))}</td><td>${e.rule || '–'}</td><td>${fmt(e.dcpa_nm)}</td><td>${e.compliance === 'complied' ? '✓' : e.compliance === 'breached' ? '✗' : '–'}</td></tr>`).join('') : '';
  const e = enc.find((x) => x.vessel === S.selected);
  $('vessel-info').innerHTML = e ? [
    `<b>vessels[${e.vessel}]</b>: ${esc(e.encounter.replace(/_/g, ' '))}${e.role ? `, own ship ${esc(e.role.replace(/_/g, ' '))}` : ''}${e.rule ? ` (rule ${e.rule})` : ''}`,
    `DCPA ${fmt(e.dcpa_nm, 3)} Nm at TCPA ${duration(e.tcpa_s)}`,
    e.dangerous_from_s != null ? `dangerous from ${duration(e.dangerous_from_s)}` : 'never dangerous',
    e.first_alteration ? `first alteration at ${duration(e.first_alteration.t_s)}: ${fmt(e.first_alteration.size_deg, 0)}° to ${esc(e.first_alteration.side)}` : '',
    `compliance: ${esc(e.compliance.replace(/_/g, ' '))}`,
    ...(e.breaches || []).map((b) => `✗ ${esc(b)}`),
  ].filter(Boolean).join('<br>') : '';
  const slider = $('time');
  slider.max = String(Math.max(1, Math.round(r ? r.duration_s : 1)));
  slider.value = String(Math.round(S.t));
  $('time-label').textContent = `t = ${duration(S.t)} of ${duration(r ? r.duration_s : 0)}`;
  document.body.classList.toggle('no-frame', !S.doc.frame);
}

function syncInputs() {
  document.querySelectorAll('[data-field]').forEach((el) => {
    const v = getPath(el.dataset.field);
    el.value = v == null ? '' : v;
  });
}

document.querySelectorAll('[data-field]').forEach((el) => {
  el.addEventListener('input', () => {
    const f = el.dataset.field;
    if (el.tagName === 'SELECT') setPath(f, el.value);
    else if (el.value.trim() === '') setPath(f, f === 'ship.max_turn_rate' ? undefined : null);
    else setPath(f, Number(el.value));
    render();
    schedulePlan();
  });
});

$('show-field').addEventListener('change', () => {
  if ($('show-field').checked) loadField(); else render();
});
$('fit').addEventListener('click', () => { fitView(); render(); });
$('encounters').addEventListener('click', (ev) => {
  const tr = ev.target.closest('tr[data-vessel]');
  if (tr) { S.selected = Number(tr.dataset.vessel); render(); renderPanel(); }
});

// ---- replay ----

$('time').addEventListener('input', () => {
  S.t = Number($('time').value);
  render();
  renderPanel();
});

$('play').addEventListener('click', () => {
  S.playing = !S.playing;
  $('play').textContent = S.playing ? '❚❚ Pause' : '▶ Play';
  if (!S.playing) return;
  const dur = S.report ? S.report.duration_s : 0;
  if (S.t >= dur) S.t = 0;
  let last = performance.now();
  const step = (now) => {
    if (!S.playing) return;
    const end = S.report ? S.report.duration_s : 0;
    S.t = Math.min(end, S.t + (now - last) / 1000 * end / 20); // the voyage in 20 s
    last = now;
    render();
    renderPanel();
    if (S.t >= end) { S.playing = false; $('play').textContent = '▶ Play'; return; }
    requestAnimationFrame(step);
  };
  requestAnimationFrame(step);
});

// ---- dragging ----

let drag = null;

svg.addEventListener('pointerdown', (ev) => {
  const el = ev.target.closest('[data-drag]');
  if (!el) return;
  const [kind, i] = el.dataset.drag.split(':');
  const T = transform();
  const r = svg.getBoundingClientRect();
  drag = {kind, i: Number(i), last: T.inv(ev.clientX - r.left, ev.clientY - r.top), moved: false};
  svg.setPointerCapture(ev.pointerId);
  ev.preventDefault();
});

svg.addEventListener('pointermove', (ev) => {
  if (!drag) return;
  const T = transform();
  const r = svg.getBoundingClientRect();
  const p = T.inv(ev.clientX - r.left, ev.clientY - r.top);
  const dx = p[0] - drag.last[0], dy = p[1] - drag.last[1];
  if (dx === 0 && dy === 0) return;
  moveBy(drag, dx, dy);
  drag.last = p;
  drag.moved = true;
  render();
  schedulePlan();
});

function endDrag() {
  if (!drag) return;
  const d = drag;
  drag = null;
  if (!d.moved && d.kind === 'vessel') { S.selected = d.i; renderPanel(); render(); return; }
  if (d.moved) { schedulePlan(); if (d.kind === 'start' || d.kind === 'goal') loadChart(); }
}
svg.addEventListener('pointerup', endDrag);
svg.addEventListener('pointercancel', endDrag);

// ---- downloads ----

function save(name, type, text) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(new Blob([text], {type}));
  a.download = name;
  document.body.appendChild(a);
  a.click();
  setTimeout(() => { URL.revokeObjectURL(a.href); a.remove(); }, 1000);
}

document.querySelectorAll('[data-download]').forEach((b) => {
  b.addEventListener('click', async () => {
    const what = b.dataset.download;
    $('download-error').textContent = '';
    if (what === 'report') {
      if (S.report) save('report.json', 'application/json', JSON.stringify(S.report, null, 2) + '\n');
      return;
    }
    const r = await fetch('/api/export/' + what, {method: 'POST', headers: {'content-type': 'application/json'}, body: JSON.stringify(S.doc)});
    if (!r.ok) {
      const e = await r.json().catch(() => ({error: r.statusText}));
      $('download-error').textContent = e.error;
      return;
    }
    const cd = r.headers.get('content-disposition') || '';
    const m = /filename="([^"]+)"/.exec(cd);
    save(m ? m[1] : 'seafield.' + what, r.headers.get('content-type') || 'text/plain', await r.text());
  });
});

// ---- start ----

let resized = null;
window.addEventListener('resize', () => {
  render();
  clearTimeout(resized);
  resized = setTimeout(() => { loadGraticule(); if ($('show-field').checked) loadField(); }, 300);
});

async function start() {
  const a = await api('/api/scenario');
  if (!a.ok) { $('status-line').textContent = a.body.error; return; }
  S.doc = a.body.scenario;
  S.name = a.body.name;
  S.charts = a.body.charts || [];
  $('name').textContent = (S.doc.name ? S.doc.name + ' · ' : '') + S.name;
  syncInputs();
  fitView();
  render();
  renderPanel();
  loadChart();
  await plan();
  fitView();
  render();
}

start();
