// The live web map (served by `fleetslam web`, docs/clients.md): the occupancy map as tiles, every vehicle's
// trajectory and pose, road boundaries, moving objects and an ego's merged view with its warnings, following the
// server's updates (Server-Sent Events from Subscribe at /api/events) without a reload. Plain JavaScript and a
// canvas; world frame x east, y north, metres.
'use strict';

const COLORS = ['#1f77b4', '#ff7f0e', '#2ca02c', '#9467bd', '#8c564b', '#e377c2', '#17becf', '#bcbd22'];
const BACKGROUND = '#cdcdcd';  // the map's unknown grey (205), so the tiles' edges do not show
const EGO_RADIUS_M = 50;

const state = {
  status: null,          // GetStatus
  vehicles: new Map(),   // id -> {status, color, pose: {x_m, y_m, yaw_rad}, trajectory: [[x, y, yaw]], objects: []}
  maps: new Map(),       // id -> {resolution_m, tile_edge_m, tiles: Map("i,j" -> {bitmap, dirty, loading}), boundaries: []}
  ego: null,
  view: {cx: 0, cy: 0, scale: 2, auto: true},  // scale: pixels per metre; auto: fit to the data until the user pans or zooms
  stats: {events: 0, poseEvents: 0, mapEvents: 0, tilesDrawn: 0, trajectoryPoints: 0, boundaryLines: 0, objectsDrawn: 0,
          errors: 0},
  serverConnected: false,
  needsDraw: true,
};
window.fleetslam = state;  // for the browser test and for anyone at the console

const $ = (id) => document.getElementById(id);

// ---- fetching -------------------------------------------------------------------------------------------------

class ApiError extends Error {
  constructor(status, message) {
    super(message);
    this.status = status;
  }
}

// Fetches an endpoint; an answer the server refused (4xx: an unknown vehicle, nothing mapped yet) is an ApiError
// for the caller to show where it belongs; the web map's own failures (5xx, no answer) go to the error banner too.
async function api(path, as = 'json') {
  let response;
  try {
    response = await fetch(path, {cache: 'no-store'});
  } catch (e) {
    showError(`${path}: no answer from fleetslam web (${e.message})`);
    throw new ApiError(0, e.message);
  }
  if (!response.ok) {
    let message = response.statusText;
    try {
      message = (await response.json()).error || message;
    } catch (e) { /* not JSON */ }
    if (response.status >= 500) showError(`${path}: ${message}`);
    throw new ApiError(response.status, message);
  }
  clearError(path);
  return as === 'json' ? response.json() : response.blob();
}

const errors = new Map();  // path prefix -> message
function showError(message) {
  const key = message.split('?')[0].split(':')[0];
  errors.set(key, message);
  state.stats.errors++;
  renderErrors();
}
function clearError(path) {
  if (errors.delete(path.split('?')[0])) renderErrors();
}
function renderErrors() {
  const box = $('error');
  box.textContent = [...errors.values()].join('\n');
  box.hidden = errors.size === 0;
  document.body.dataset.state = errors.size ? 'error' : (state.status ? 'ready' : 'loading');
}

// Runs `task` at most every `interval_ms`, and once more after the last request within an interval.
function throttle(task, interval_ms) {
  let last = 0, timer = null, running = false;
  const run = async () => {
    timer = null;
    if (running) {
      timer = setTimeout(run, interval_ms);
      return;
    }
    running = true;
    last = Date.now();
    try {
      await task();
    } catch (e) {
      if (!(e instanceof ApiError)) showError(`${task.name || 'update'}: ${e.message}`);
    } finally {
      running = false;
    }
  };
  return () => {
    if (timer) return;
    timer = setTimeout(run, Math.max(0, last + interval_ms - Date.now()));
  };
}

// ---- the server's state ---------------------------------------------------------------------------------------

function vehicleEntry(id) {
  if (!state.vehicles.has(id)) {
    state.vehicles.set(id, {status: null, color: COLORS[state.vehicles.size % COLORS.length], pose: null,
                            trajectory: [], objects: [], refreshTrajectory: null, refreshObjects: null});
    const v = state.vehicles.get(id);
    v.refreshTrajectory = throttle(async function trajectory() { await loadTrajectory(id); }, 2000);
    v.refreshObjects = throttle(async function objects() { await loadObjects(id); }, 1000);
  }
  return state.vehicles.get(id);
}

function mapEntry(id) {
  if (!state.maps.has(id)) {
    state.maps.set(id, {resolution_m: 0, tile_edge_m: 0, tiles: new Map(), boundaries: [], version: 0,
                        refreshTiles: null, refreshBoundaries: null});
    const m = state.maps.get(id);
    m.refreshTiles = throttle(async function tiles() { await loadTiles(id); }, 1000);
    m.refreshBoundaries = throttle(async function boundaries() { await loadBoundaries(id); }, 3000);
  }
  return state.maps.get(id);
}

async function loadStatus() {
  const status = await api('/api/status');
  state.status = status;
  const seen = new Set();
  for (const s of status.vehicles) {
    seen.add(s.vehicle_id);
    const v = vehicleEntry(s.vehicle_id);
    const first = v.status === null;
    v.status = s;
    if (first) {
      v.refreshTrajectory();
      v.refreshObjects();
    }
  }
  for (const id of [...state.vehicles.keys()]) if (!seen.has(id)) state.vehicles.delete(id);
  for (const m of status.maps) {
    const first = !state.maps.has(m.map_id);
    mapEntry(m.map_id);
    if (first) {
      state.maps.get(m.map_id).refreshTiles();
      state.maps.get(m.map_id).refreshBoundaries();
    }
  }
  if (!state.ego && status.vehicles.length) selectEgo(status.vehicles[0].vehicle_id);
  renderVehicles();
  renderErrors();
  state.needsDraw = true;
}

async function loadTrajectory(id) {
  const t = await api(`/api/trajectory?vehicle=${encodeURIComponent(id)}`);
  const v = vehicleEntry(id);
  v.trajectory = t.points;
  v.source = t.source;
  if (t.points.length) {
    const [x, y, yaw] = t.points[t.points.length - 1];
    if (!v.pose) v.pose = {x_m: x, y_m: y, yaw_rad: yaw};
  }
  if (state.view.auto) fit();
  state.needsDraw = true;
}

async function loadObjects(id) {
  const r = await api(`/api/objects?vehicle=${encodeURIComponent(id)}`);
  vehicleEntry(id).objects = r.objects || [];
  state.needsDraw = true;
}

async function loadBoundaries(mapId) {
  try {
    const g = await api(`/api/boundaries.geojson?map=${encodeURIComponent(mapId)}`);
    mapEntry(mapId).boundaries = g.features.map((f) => f.properties.points_world_m);
  } catch (e) {
    if (!(e instanceof ApiError) || e.status !== 409) throw e;  // 409: road boundaries disabled on the server
    mapEntry(mapId).boundaries = [];
  }
  state.needsDraw = true;
}

// The map's tile listing; tiles new or marked dirty (by a map event) are fetched again, a few at a time.
async function loadTiles(mapId) {
  const m = mapEntry(mapId);
  const listing = await api(`/api/tiles?map=${encodeURIComponent(mapId)}`);
  m.resolution_m = listing.resolution_m;
  m.tile_edge_m = listing.tile_edge_m;
  for (const [i, j] of listing.tiles) {
    const key = `${i},${j}`;
    if (!m.tiles.has(key)) m.tiles.set(key, {i, j, bitmap: null, dirty: true, loading: false});
  }
  const todo = [...m.tiles.values()].filter((t) => t.dirty && !t.loading);
  for (let k = 0; k < todo.length; k += 4) {
    await Promise.all(todo.slice(k, k + 4).map((t) => loadTile(mapId, t)));
  }
  if (state.view.auto) fit();
}

async function loadTile(mapId, tile) {
  tile.loading = true;
  tile.dirty = false;
  try {
    const blob = await api(`/api/tile.png?map=${encodeURIComponent(mapId)}&i=${tile.i}&j=${tile.j}`, 'blob');
    tile.bitmap = await createImageBitmap(blob);
    state.needsDraw = true;
  } finally {
    tile.loading = false;
  }
}

// ---- the ego's merged view ------------------------------------------------------------------------------------

function selectEgo(id) {
  state.ego = id;
  $('ego-name').textContent = id;
  renderVehicles();
  refreshEgo();
}

const refreshEgo = throttle(async function mergedView() {
  const id = state.ego;
  if (!id) return;
  const query = `ego=${encodeURIComponent(id)}&radius=${EGO_RADIUS_M}`;
  let view;
  try {
    view = await api(`/api/merged-view?${query}`);
  } catch (e) {
    if (!(e instanceof ApiError) || e.status === 0 || e.status >= 500) throw e;
    $('ego-message').textContent = `no merged view yet: ${e.message}`;  // e.g. no pose yet, not in the map's frame
    $('ego-image').hidden = true;
    $('warnings').replaceChildren();
    return;
  }
  if (id !== state.ego) return;
  $('ego-message').textContent = `${view.vehicles.length} vehicles merged, ${view.merged_objects.length} objects ` +
      `within ${view.radius_m} m at ${(Number(view.stamp_ns) * 1e-9).toFixed(1)} s`;
  const blob = await api(`/api/merged-view.png?${query}`, 'blob');
  const image = $('ego-image');
  if (image.src) URL.revokeObjectURL(image.src);
  image.src = URL.createObjectURL(blob);
  image.hidden = false;
  const warnings = view.warnings.map((w) => {
    const li = document.createElement('li');
    li.className = w.level;
    const ttc = w.time_to_collision_s === undefined ? 'not closing' : `TTC ${w.time_to_collision_s.toFixed(1)} s`;
    li.textContent = `${w.level.replace('WARNING_LEVEL_', '')}: object ${w.object_id} seen by ${w.seen_by_vehicle_id}, ` +
        `gap ${w.distance_m.toFixed(1)} m, ${ttc}${w.occluded_from_ego ? ', hidden from the ego' : ''}`;
    return li;
  });
  if (!warnings.length) {
    const li = document.createElement('li');
    li.className = 'none';
    li.textContent = 'no collision warnings';
    warnings.push(li);
  }
  $('warnings').replaceChildren(...warnings);
  $('left-out').replaceChildren(...view.left_out.map((l) => {
    const li = document.createElement('li');
    li.textContent = `left out: ${l.vehicle_id}: ${l.detail || l.reason}`;
    return li;
  }));
}, 1000);

// ---- the vehicle list -----------------------------------------------------------------------------------------

function vehicleState(s) {
  if (s.restored) return 'restored';
  if (s.finished) return 'finished';
  if (s.streaming) return 'streaming';
  return 'idle';
}

function renderVehicles() {
  const items = [];
  for (const [id, v] of state.vehicles) {
    if (!v.status) continue;
    const s = v.status;
    const li = document.createElement('li');
    li.className = 'vehicle' + (id === state.ego ? ' selected' : '');
    li.dataset.vehicle = id;
    li.style.borderLeftColor = v.color;
    const name = document.createElement('span');
    name.className = 'name';
    name.textContent = id;
    const st = document.createElement('span');
    st.className = 'state';
    st.textContent = vehicleState(s);
    const detail = document.createElement('div');
    detail.className = 'detail';
    const pose = v.pose ? ` · (${v.pose.x_m.toFixed(1)}, ${v.pose.y_m.toFixed(1)}) m` : '';
    detail.textContent = `map ${s.map_id} · ${s.messages_processed}/${s.messages_accepted} msgs · ` +
        `${s.scans_processed} scans · ${Number(s.distance_travelled_m).toFixed(0)} m · queue ${s.queue_depth}` +
        ` · ${s.merge && s.merge.frame ? 'frame ' + s.merge.frame : s.world_alignment}` +
        `${s.optimized ? ' · optimized' : ''}${Number(s.messages_rejected) ? ' · ' + s.messages_rejected + ' rejected' : ''}` +
        pose;
    li.append(name, st, detail);
    li.addEventListener('click', () => selectEgo(id));
    items.push(li);
  }
  $('vehicles').replaceChildren(...items);
  $('vehicle-count').textContent = items.length;
  $('no-vehicles').hidden = items.length > 0;
  const maps = state.status ? state.status.maps.length : 0;
  $('summary').textContent = state.status
      ? `${state.status.version ? 'server ' + state.status.version + ' · ' : ''}${items.length} vehicles · ${maps} maps`
      : '';
}

// ---- events ---------------------------------------------------------------------------------------------------

function connectEvents() {
  const events = new EventSource('/api/events');
  const connection = $('connection');
  events.addEventListener('server', (e) => {
    const s = JSON.parse(e.data);
    state.serverConnected = s.connected;
    connection.textContent = s.connected ? 'live' : `server unreachable: ${s.error}`;
    connection.className = 'connection ' + (s.connected ? 'ok' : (s.error === 'connecting' ? 'pending' : 'down'));
    if (s.connected) refreshStatus();
  });
  events.addEventListener('pose', (e) => {
    const p = JSON.parse(e.data);
    state.stats.events++;
    state.stats.poseEvents++;
    const v = vehicleEntry(p.vehicle_id);
    v.pose = {x_m: p.x_m, y_m: p.y_m, yaw_rad: p.yaw_rad};
    const last = v.trajectory[v.trajectory.length - 1];
    if (!last || Math.hypot(last[0] - p.x_m, last[1] - p.y_m) > 0.5) v.trajectory.push([p.x_m, p.y_m, p.yaw_rad]);
    v.refreshTrajectory();  // the optimised trajectory moves older poses too
    v.refreshObjects();
    if (!v.status) refreshStatus();
    if (p.vehicle_id === state.ego) refreshEgo();
    refreshStatus();
    state.needsDraw = true;
  });
  events.addEventListener('map', (e) => {
    const u = JSON.parse(e.data);
    state.stats.events++;
    state.stats.mapEvents++;
    const m = mapEntry(u.map_id);
    m.version = u.map_version;
    for (const t of m.tiles.values()) {  // tiles the changed region touches are fetched again
      const x0 = t.i * m.tile_edge_m, y0 = t.j * m.tile_edge_m;
      if (x0 <= u.max_x_m && x0 + m.tile_edge_m >= u.min_x_m && y0 <= u.max_y_m && y0 + m.tile_edge_m >= u.min_y_m) {
        t.dirty = true;
      }
    }
    m.refreshTiles();
    m.refreshBoundaries();
  });
  events.onerror = () => {
    connection.textContent = 'fleetslam web unreachable (retrying)';
    connection.className = 'connection down';
  };
}

const refreshStatus = throttle(async function status() { await loadStatus(); }, 1000);

// ---- drawing --------------------------------------------------------------------------------------------------

const canvas = () => $('map');

function toScreen(x, y) {
  const c = canvas();
  return [(x - state.view.cx) * state.view.scale + c.width / 2, c.height / 2 - (y - state.view.cy) * state.view.scale];
}

function toWorld(px, py) {
  const c = canvas();
  return [(px - c.width / 2) / state.view.scale + state.view.cx, (c.height / 2 - py) / state.view.scale + state.view.cy];
}

// The view that shows every tile and trajectory.
function fit() {
  let minX = Infinity, minY = Infinity, maxX = -Infinity, maxY = -Infinity;
  const add = (x, y) => {
    minX = Math.min(minX, x); minY = Math.min(minY, y); maxX = Math.max(maxX, x); maxY = Math.max(maxY, y);
  };
  for (const m of state.maps.values()) {
    for (const t of m.tiles.values()) {
      add(t.i * m.tile_edge_m, t.j * m.tile_edge_m);
      add((t.i + 1) * m.tile_edge_m, (t.j + 1) * m.tile_edge_m);
    }
  }
  for (const v of state.vehicles.values()) for (const [x, y] of v.trajectory) add(x, y);
  if (!isFinite(minX)) return;
  const c = canvas();
  const ratio = window.devicePixelRatio || 1;
  const w = c.clientWidth * ratio, h = c.clientHeight * ratio;
  state.view.cx = (minX + maxX) / 2;
  state.view.cy = (minY + maxY) / 2;
  state.view.scale = Math.max(0.05, Math.min(w / Math.max(maxX - minX, 10), h / Math.max(maxY - minY, 10)) * 0.95);
  state.needsDraw = true;
}

function draw() {
  const c = canvas();
  const ratio = window.devicePixelRatio || 1;
  const w = Math.round(c.clientWidth * ratio), h = Math.round(c.clientHeight * ratio);
  if (c.width !== w || c.height !== h) {
    c.width = w;
    c.height = h;
  }
  const g = c.getContext('2d');
  g.fillStyle = BACKGROUND;
  g.fillRect(0, 0, w, h);
  let tilesDrawn = 0, points = 0, boundaryLines = 0, objects = 0;
  if ($('layer-tiles').checked) {
    g.imageSmoothingEnabled = false;
    for (const m of state.maps.values()) {
      const edge = m.tile_edge_m * state.view.scale;
      for (const t of m.tiles.values()) {
        if (!t.bitmap) continue;
        const [sx, sy] = toScreen(t.i * m.tile_edge_m, (t.j + 1) * m.tile_edge_m);
        if (sx > w || sy > h || sx + edge < 0 || sy + edge < 0) continue;
        g.drawImage(t.bitmap, sx, sy, edge, edge);
        tilesDrawn++;
      }
    }
  }
  if ($('layer-boundaries').checked) {
    g.strokeStyle = '#d500f9';
    g.lineWidth = 2.5 * ratio;
    for (const m of state.maps.values()) {
      for (const line of m.boundaries) {
        g.beginPath();
        line.forEach(([x, y], k) => (k ? g.lineTo(...toScreen(x, y)) : g.moveTo(...toScreen(x, y))));
        g.stroke();
        boundaryLines++;
      }
    }
  }
  for (const v of state.vehicles.values()) {
    if ($('layer-trajectories').checked && v.trajectory.length > 1) {
      g.strokeStyle = v.color;
      g.lineWidth = 2 * ratio;
      g.beginPath();
      v.trajectory.forEach(([x, y], k) => (k ? g.lineTo(...toScreen(x, y)) : g.moveTo(...toScreen(x, y))));
      g.stroke();
    }
    points += v.trajectory.length;
    if ($('layer-objects').checked) {
      for (const o of v.objects) {
        const p = o.T_world_object || o.t_world_object;
        if (!p) continue;
        drawBox(g, p.x_m, p.y_m, p.yaw_rad || 0, Math.max(o.length_m, 1), Math.max(o.width_m, 1), '#ffeb3b', v.color, ratio);
        objects++;
      }
    }
    if (v.pose) drawVehicle(g, v, ratio);
  }
  state.stats.tilesDrawn = tilesDrawn;
  state.stats.trajectoryPoints = points;
  state.stats.boundaryLines = boundaryLines;
  state.stats.objectsDrawn = objects;
  const metres = niceLength(120 / state.view.scale * ratio);
  $('scale').textContent = `${metres} m = ${(metres * state.view.scale / ratio).toFixed(0)} px`;
}

function drawBox(g, x, y, yaw, length, width, fill, stroke, ratio) {
  const [sx, sy] = toScreen(x, y);
  g.save();
  g.translate(sx, sy);
  g.rotate(-yaw);
  g.fillStyle = fill;
  g.strokeStyle = stroke;
  g.lineWidth = 1.5 * ratio;
  const l = length * state.view.scale, wd = width * state.view.scale;
  g.fillRect(-l / 2, -wd / 2, l, wd);
  g.strokeRect(-l / 2, -wd / 2, l, wd);
  g.restore();
}

// The vehicle's pose: an arrow at least 14 px long, pointing along its heading, with its name.
function drawVehicle(g, v, ratio) {
  const [sx, sy] = toScreen(v.pose.x_m, v.pose.y_m);
  const size = Math.max(14 * ratio, 4.6 * state.view.scale);
  g.save();
  g.translate(sx, sy);
  g.rotate(-v.pose.yaw_rad);
  g.beginPath();
  g.moveTo(size * 0.6, 0);
  g.lineTo(-size * 0.4, size * 0.35);
  g.lineTo(-size * 0.2, 0);
  g.lineTo(-size * 0.4, -size * 0.35);
  g.closePath();
  g.fillStyle = v.color;
  g.fill();
  g.strokeStyle = '#000';
  g.lineWidth = 1.5 * ratio;
  g.stroke();
  g.restore();
  g.font = `${12 * ratio}px system-ui, sans-serif`;
  g.fillStyle = '#000';
  g.fillText(v.status ? v.status.vehicle_id : '', sx + size * 0.7, sy - size * 0.4);
}

function niceLength(m) {
  const p = Math.pow(10, Math.floor(Math.log10(m)));
  for (const f of [1, 2, 5]) if (f * p >= m) return f * p;
  return 10 * p;
}

function frame() {
  if (state.needsDraw) {
    state.needsDraw = false;
    draw();
  }
  requestAnimationFrame(frame);
}

// ---- interaction ----------------------------------------------------------------------------------------------

function setupInteraction() {
  const c = canvas();
  let drag = null;
  c.addEventListener('mousedown', (e) => { drag = {x: e.clientX, y: e.clientY}; });
  window.addEventListener('mouseup', () => { drag = null; });
  c.addEventListener('mousemove', (e) => {
    const ratio = window.devicePixelRatio || 1;
    const r = c.getBoundingClientRect();
    const [x, y] = toWorld((e.clientX - r.left) * ratio, (e.clientY - r.top) * ratio);
    $('cursor').textContent = `x ${x.toFixed(1)} m, y ${y.toFixed(1)} m`;
    if (!drag) return;
    state.view.cx -= (e.clientX - drag.x) * ratio / state.view.scale;
    state.view.cy += (e.clientY - drag.y) * ratio / state.view.scale;
    drag = {x: e.clientX, y: e.clientY};
    state.view.auto = false;
    state.needsDraw = true;
  });
  c.addEventListener('wheel', (e) => {
    e.preventDefault();
    const ratio = window.devicePixelRatio || 1;
    const r = c.getBoundingClientRect();
    const px = (e.clientX - r.left) * ratio, py = (e.clientY - r.top) * ratio;
    const [x, y] = toWorld(px, py);
    state.view.scale *= Math.exp(-e.deltaY * 0.0015);
    const [x2, y2] = toWorld(px, py);  // keep the point under the cursor
    state.view.cx += x - x2;
    state.view.cy += y - y2;
    state.view.auto = false;
    state.needsDraw = true;
  }, {passive: false});
  $('fit').addEventListener('click', () => {
    state.view.auto = true;
    fit();
  });
  for (const id of ['layer-tiles', 'layer-trajectories', 'layer-boundaries', 'layer-objects']) {
    $(id).addEventListener('change', () => { state.needsDraw = true; });
  }
  window.addEventListener('resize', () => { state.needsDraw = true; });
}

setupInteraction();
connectEvents();
refreshStatus();
setInterval(refreshStatus, 5000);  // counters change without events (queue, finished)
requestAnimationFrame(frame);
