// The page of `vtolkit report` (docs/report.md). scripts/report.py inlines this file into a module
// script after `const has3d` and `const THREE` (three.js, from an import map of a data: URL, only
// when a replay is 6DOF). Everything it shows is in the JSON element #vtolkit-data: the summary of
// summary.json as written (nothing is recomputed), the per-run metrics of runs.csv, and the replayed
// trajectories. The page loads nothing.

const data = JSON.parse(document.getElementById("vtolkit-data").textContent);
const app = document.getElementById("app");
const COLORS = ["#1f6fb4", "#e0701a", "#2a9a46", "#c9303a", "#8a5cc0", "#7f5a4a", "#d46fb6", "#6f7780",
                "#aaae1f", "#1fb0c2"];

function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === "class") e.className = v;
    else if (k === "text") e.textContent = v;
    else e.setAttribute(k, v);
  }
  for (const c of children) e.append(c);
  return e;
}

// A number as shown (4 significant digits), with the exact value and its key in summary.json kept on
// the element, so that a reader (and tests/report) can check the one against the other.
function num(v, key) {
  if (v === null || v === undefined) return el("span", { class: "num", "data-key": key, "data-value": "", text: "-" });
  const text = v === 0 || (Math.abs(v) >= 1e-3 && Math.abs(v) < 1e6) ? String(Number(v.toPrecision(4))) : v.toPrecision(4);
  return el("span", { class: "num", "data-key": key, "data-value": String(v), text });
}

function ciCell(v, ci, key, suffix = "") {
  const td = el("td");
  td.append(num(v, key), suffix);
  if (ci) {
    const s = el("span", { class: "ci" }, " [", num(ci[0], key + "_ci95/0"), suffix, ", ",
                 num(ci[1], key + "_ci95/1"), suffix, "]");
    td.append(s);
  }
  return td;
}

function header() {
  app.append(el("h1", { text: data.title || "vtolkit report" }));
  if (data.description) app.append(el("p", { class: "meta", text: data.description }));
  const bits = [`source ${data.source}`];
  if (data.model) bits.push(`model ${data.model}`);
  if (data.kind === "campaign") bits.push(`${data.runs} runs \u00d7 ${data.controllers.length} controllers`);
  app.append(el("p", { class: "meta", text: bits.join(" \u00b7 ") }));
}

function unitOf(m) {
  const d = (data.metric_definitions || {})[m];
  return d && d.unit ? ` [${d.unit}]` : "";
}

function campaignSummary() {
  const st = data.statistics;
  app.append(el("h2", { text: "Status" }));
  const status = el("table", { id: "status-table" });
  status.append(el("tr", {}, el("th", { class: "l", text: "controller" }), el("th", { class: "l", text: "runs by status" })));
  for (const c of data.controllers) {
    const s = st.controllers[c].status || {};
    status.append(el("tr", {}, el("td", { class: "l", text: c }),
                     el("td", { class: "l", text: Object.entries(s).map(([k, v]) => `${k} ${v}`).join(", ") })));
  }
  app.append(status);

  app.append(el("h2", { text: "Summary (mean and median with 95% confidence intervals, from summary.json)" }));
  const t = el("table", { id: "summary-table" });
  t.append(el("tr", {}, ...["metric", "controller"].map((h) => el("th", { class: "l", text: h })),
                ...["mean [95% CI]", "median [95% CI]", "sd", "min", "max", "n"].map((h) => el("th", { text: h }))));
  for (const m of data.metrics) {
    data.controllers.forEach((c, i) => {
      const s = ((st.controllers[c] || {}).metrics || {})[m];
      if (!s) return;
      const key = `controllers/${c}/metrics/${m}`;
      t.append(el("tr", {}, el("td", { class: "l", text: i === 0 ? m + unitOf(m) : "" }), el("td", { class: "l", text: c }),
                  ciCell(s.mean, s.mean_ci95, key + "/mean"), ciCell(s.median, s.median_ci95, key + "/median"),
                  el("td", {}, num(s.sd, key + "/sd")), el("td", {}, num(s.min, key + "/min")),
                  el("td", {}, num(s.max, key + "/max")), el("td", {}, num(s.n, key + "/n"))));
    });
  }
  app.append(t);

  for (const [pi, p] of (st.pairs || []).entries()) {
    app.append(el("h2", { text: `Paired: ${p.b} vs ${p.a} (b wins = lower value)` }));
    const pt = el("table", { class: "pair-table" });
    pt.append(el("tr", {}, el("th", { class: "l", text: "metric" }),
                 ...["b wins [95% CI]", "b wins", "a wins", "ties", "sign p", "mean diff b \u2212 a [95% CI]", "n", "excluded"]
                   .map((h) => el("th", { text: h }))));
    for (const m of data.metrics) {
      const s = (p.metrics || {})[m];
      if (!s) continue;
      const key = `pairs/${pi}/metrics/${m}`;
      pt.append(el("tr", {}, el("td", { class: "l", text: m }),
                   ciCell(s.b_win_percent, s.b_win_percent_ci95, key + "/b_win_percent", "%"),
                   el("td", {}, num(s.b_wins, key + "/b_wins")), el("td", {}, num(s.a_wins, key + "/a_wins")),
                   el("td", {}, num(s.ties, key + "/ties")), el("td", {}, num(s.sign_test_p, key + "/sign_test_p")),
                   ciCell(s.mean_difference, s.mean_difference_ci95, key + "/mean_difference"),
                   el("td", {}, num(s.n, key + "/n")), el("td", {}, num(s.excluded, key + "/excluded"))));
    }
    app.append(pt);
  }
}

function runSummary() {
  const s = data.run_summary;
  if (!s) return;
  app.append(el("h2", { text: "Summary (from the run's summary JSON)" }));
  app.append(el("p", {}, `status ${s.status} at t = `, num(s.t_end, "t_end"), " s"));
  const t = el("table", { id: "summary-table" });
  t.append(el("tr", {}, el("th", { class: "l", text: "metric" }), el("th", { text: "value" }), el("th", { class: "l", text: "unit" })));
  for (const [m, v] of Object.entries(s.metrics))
    t.append(el("tr", {}, el("td", { class: "l", text: m }), el("td", {}, num(v, `metrics/${m}`)),
                el("td", { class: "l", text: s.units[m] || "" })));
  app.append(t);
}

// ---- histograms (hand-drawn SVG: a few rectangles do not need a plotting library) -----------------

const SVG = "http://www.w3.org/2000/svg";
function svg(tag, attrs) {
  const e = document.createElementNS(SVG, tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  return e;
}

function histograms() {
  app.append(el("h2", { text: "Distributions (per-run metrics of runs.csv)" }));
  const legend = el("div", { class: "legend" });
  data.controllers.forEach((c, i) => legend.append(el("span", {}, el("span", { class: "swatch", style: `background:${COLORS[i % COLORS.length]}` }), c)));
  app.append(legend);
  const box = el("div", { class: "hists" });
  const W = 360, H = 190, L = 36, B = 34, T = 8, R = 10, NB = 24;
  for (const m of data.metrics) {
    const series = data.controllers.map((c) => (data.per_run[c][m] || []).filter((v) => v !== null && Number.isFinite(v)));
    const all = series.flat();
    const div = el("div", { class: "hist", "data-metric": m });
    div.append(el("div", { class: "name", text: m + unitOf(m) }));
    if (all.length === 0) { div.append(el("div", { text: "no values" })); box.append(div); continue; }
    let lo = Math.min(...all), hi = Math.max(...all);
    if (hi === lo) { lo -= 0.5 * Math.abs(lo) || 0.5; hi += 0.5 * Math.abs(hi) || 0.5; }
    const counts = series.map((vs) => {
      const n = new Array(NB).fill(0);
      for (const v of vs) n[Math.min(NB - 1, Math.floor((v - lo) / (hi - lo) * NB))]++;
      return n;
    });
    const top = Math.max(1, ...counts.flat());
    const s = svg("svg", { width: W, height: H, viewBox: `0 0 ${W} ${H}` });
    const bw = (W - L - R) / NB;
    counts.forEach((n, ci) => n.forEach((k, b) => {
      if (!k) return;
      const h = (H - T - B) * k / top;
      s.append(svg("rect", { x: L + b * bw, y: H - B - h, width: bw, height: h, fill: COLORS[ci % COLORS.length], "fill-opacity": 0.45,
                             stroke: COLORS[ci % COLORS.length], "stroke-width": 1 }));
    }));
    s.append(svg("line", { x1: L, y1: H - B, x2: W - R, y2: H - B, stroke: "#333" }));
    s.append(svg("line", { x1: L, y1: T, x2: L, y2: H - B, stroke: "#333" }));
    const label = (x, y, text, anchor) => { const t = svg("text", { x, y, "font-size": 11, "text-anchor": anchor }); t.textContent = text; s.append(t); };
    label(L, H - B + 14, Number(lo.toPrecision(3)), "start");
    label(W - R, H - B + 14, Number(hi.toPrecision(3)), "end");
    label((L + W - R) / 2, H - 6, `${all.length} values, ${NB} bins`, "middle");
    label(L - 4, T + 10, top, "end");
    label(L - 4, H - B, 0, "end");
    div.append(s);
    box.append(div);
  }
  app.append(box);
}

// ---- replay ----------------------------------------------------------------------------------------

function lowerIndex(ts, t) {  // last i with ts[i] <= t
  let a = 0, b = ts.length - 1;
  if (t <= ts[0]) return 0;
  if (t >= ts[b]) return b;
  while (b - a > 1) { const m = (a + b) >> 1; if (ts[m] <= t) a = m; else b = m; }
  return a;
}

function medianAbs(v) {  // the scale of a thrust arrow: the run's median |thrust| (about hover)
  const a = v.map(Math.abs).sort((x, y) => x - y);
  return Math.max(a[a.length >> 1], 1e-9 * (a[a.length - 1] || 1), 1e-300);
}

function bounds(xs, ys, extra) {
  let x0 = Math.min(...xs), x1 = Math.max(...xs), y0 = Math.min(...ys), y1 = Math.max(...ys);
  for (const [x, y] of extra) { x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y); }
  const span = Math.max(x1 - x0, y1 - y0, 1e-6);
  return { x0, x1, y0, y1, span };
}

class Replay2D {  // the PVTOL in its vertical plane: body, thrust vector, path, reference
  constructor(canvas, tr) {
    this.c = canvas; this.g = canvas.getContext("2d"); this.tr = tr;
    const extra = tr.reference ? [tr.reference] : [];
    this.b = bounds(tr.x, tr.y, extra);
    this.uref = medianAbs(tr.u1);
    this.vehicleVisible = true;
  }
  setVehicleVisible(v) { this.vehicleVisible = v; }
  draw(t) {
    const { c, g, tr, b } = this;
    const W = c.width, H = c.height, pad = 50;
    const s = Math.min((W - 2 * pad) / Math.max(b.x1 - b.x0, 1e-6), (H - 2 * pad) / Math.max(b.y1 - b.y0, 1e-6), (W - 2 * pad) / b.span * 4);
    const cx = (b.x0 + b.x1) / 2, cy = (b.y0 + b.y1) / 2;
    const P = (x, y) => [W / 2 + (x - cx) * s, H / 2 - (y - cy) * s];
    g.fillStyle = "#ffffff"; g.fillRect(0, 0, W, H);
    // axes through the origin, light
    g.strokeStyle = "#e3e6ea"; g.lineWidth = 1;
    const [ox, oy] = P(0, 0);
    g.beginPath(); g.moveTo(0, oy); g.lineTo(W, oy); g.moveTo(ox, 0); g.lineTo(ox, H); g.stroke();
    const i = lowerIndex(tr.t, t);
    // the whole path faint, the path so far strong
    g.strokeStyle = "#c5ccd4"; g.lineWidth = 1.5; g.beginPath();
    tr.x.forEach((x, k) => { const [px, py] = P(x, tr.y[k]); k ? g.lineTo(px, py) : g.moveTo(px, py); }); g.stroke();
    g.strokeStyle = "#1f6fb4"; g.lineWidth = 2.5; g.beginPath();
    for (let k = 0; k <= i; k++) { const [px, py] = P(tr.x[k], tr.y[k]); k ? g.lineTo(px, py) : g.moveTo(px, py); } g.stroke();
    if (tr.reference) {  // the set-point
      const [rx, ry] = P(...tr.reference);
      g.strokeStyle = "#e0701a"; g.lineWidth = 3; g.beginPath();
      g.moveTo(rx - 10, ry); g.lineTo(rx + 10, ry); g.moveTo(rx, ry - 10); g.lineTo(rx, ry + 10); g.stroke();
      g.beginPath(); g.arc(rx, ry, 14, 0, 2 * Math.PI); g.stroke();
    }
    // the body: a bar with two rotors, rotated by theta; thrust along (-sin theta, cos theta)
    const th = tr.theta[i], x = tr.x[i], y = tr.y[i];
    g.fillStyle = "#1d232b"; g.font = "14px system-ui, sans-serif";
    g.fillText(`t = ${tr.t[i].toFixed(2)} s   u1 = ${tr.u1[i].toPrecision(3)}   theta = ${th.toPrecision(3)} rad`, 12, 22);
    if (!this.vehicleVisible) return;
    const half = 0.08 * b.span * s + 12;
    const ex = [Math.cos(th), -Math.sin(th)], ey = [-Math.sin(th), -Math.cos(th)];  // screen y is down
    const [px, py] = P(x, y);
    g.strokeStyle = "#1d232b"; g.lineWidth = 6; g.lineCap = "round";
    g.beginPath(); g.moveTo(px - half * ex[0], py - half * ex[1]); g.lineTo(px + half * ex[0], py + half * ex[1]); g.stroke();
    g.fillStyle = "#1d232b";
    for (const sgn of [-1, 1]) {
      g.beginPath();
      g.ellipse(px + sgn * half * ex[0] + 6 * ey[0], py + sgn * half * ex[1] + 6 * ey[1], 14, 4, -th, 0, 2 * Math.PI);
      g.fill();
    }
    const len = Math.max(-3, Math.min(3, tr.u1[i] / this.uref)) * 0.5 * half;  // hover thrust: half the bar
    arrow(g, px, py, px + len * ey[0], py + len * ey[1], "#c9303a");
  }
}

function arrow(g, x0, y0, x1, y1, color) {
  const dx = x1 - x0, dy = y1 - y0, n = Math.hypot(dx, dy);
  g.strokeStyle = color; g.fillStyle = color; g.lineWidth = 3;
  g.beginPath(); g.moveTo(x0, y0); g.lineTo(x1, y1); g.stroke();
  if (n < 1) return;
  const ux = dx / n, uy = dy / n, h = Math.min(12, n / 2);
  g.beginPath(); g.moveTo(x1, y1); g.lineTo(x1 - h * ux - 0.5 * h * uy, y1 - h * uy + 0.5 * h * ux);
  g.lineTo(x1 - h * ux + 0.5 * h * uy, y1 - h * uy - 0.5 * h * ux); g.closePath(); g.fill();
}

let renderer3d = null;  // one WebGL context for every 6DOF replay (a browser allows only a few)
let materials3d = null;  // shared by every 6DOF replay, so that their shaders are compiled once
function materials() {
  if (!materials3d) materials3d = {
    path: new THREE.LineBasicMaterial({ color: 0xc5ccd4 }),
    trail: new THREE.LineBasicMaterial({ color: 0x1f6fb4 }),
    ref: new THREE.LineDashedMaterial({ color: 0xe0701a, dashSize: 1, gapSize: 0.6 }),
    refMarker: new THREE.MeshLambertMaterial({ color: 0xe0701a }),
    duct: new THREE.MeshLambertMaterial({ color: 0x2b3440, side: THREE.DoubleSide }),
    core: new THREE.MeshLambertMaterial({ color: 0x1f6fb4 }),
    nose: new THREE.MeshLambertMaterial({ color: 0x2a9a46 }),
  };
  return materials3d;
}

class Replay3D {  // the 6DOF rigid body (z up): body, thrust vector along body z, path, reference
  constructor(canvas, tr) {
    this.tr = tr;
    if (!renderer3d || renderer3d.domElement !== canvas) {
      if (renderer3d) renderer3d.dispose();
      renderer3d = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
      renderer3d.setSize(canvas.width, canvas.height, false);
    }
    const r = renderer3d;
    this.r = r;
    const M = materials();
    const scene = new THREE.Scene();
    scene.background = new THREE.Color(0xffffff);
    this.scene = scene;
    const hasRef = tr.ref_x !== undefined;
    const pts = tr.x.map((x, k) => new THREE.Vector3(x, tr.y[k], tr.z[k]));
    const refs = hasRef ? tr.ref_x.map((x, k) => new THREE.Vector3(x, tr.ref_y[k], tr.ref_z[k])) : [];
    const box = new THREE.Box3().setFromPoints(pts.concat(refs));
    const size = box.getSize(new THREE.Vector3());
    const span = Math.max(size.x, size.y, size.z, 0.5);
    this.span = span;
    const centre = box.getCenter(new THREE.Vector3());
    this.centre = centre;
    scene.add(new THREE.AmbientLight(0xffffff, 0.9));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6); sun.position.set(1, -2, 3); scene.add(sun);
    const grid = new THREE.GridHelper(span * 1.6, 16, 0xb8bec6, 0xe3e6ea);
    grid.rotation.x = Math.PI / 2; grid.position.set(centre.x, centre.y, box.min.z - 0.05 * span); scene.add(grid);
    scene.add(new THREE.Line(new THREE.BufferGeometry().setFromPoints(pts), M.path));
    this.trail = new THREE.Line(new THREE.BufferGeometry().setFromPoints(pts), M.trail);
    scene.add(this.trail);
    if (hasRef) {
      // dashes of span/40 (the material's are 1 and 0.6): the line distances scaled instead
      const refLine = new THREE.Line(new THREE.BufferGeometry().setFromPoints(refs.map((p) => p.clone().multiplyScalar(40 / span))), M.ref);
      refLine.computeLineDistances(); refLine.scale.setScalar(span / 40); scene.add(refLine);
      this.refMarker = new THREE.Mesh(new THREE.SphereGeometry(span * 0.025, 16, 12), M.refMarker);
      scene.add(this.refMarker);
    }
    // the vehicle: a duct (ring) around a centre body, its axis the body z axis; thrust arrow on it
    const body = new THREE.Group();
    const s = span * 0.09;
    const duct = new THREE.Mesh(new THREE.CylinderGeometry(s, s, s * 0.6, 32, 1, true), M.duct);
    duct.rotation.x = Math.PI / 2; body.add(duct);
    const core = new THREE.Mesh(new THREE.BoxGeometry(s * 0.5, s * 0.5, s * 1.0), M.core);
    body.add(core);
    const nose = new THREE.Mesh(new THREE.BoxGeometry(s * 1.4, s * 0.15, s * 0.15), M.nose);
    nose.position.x = s * 0.7; body.add(nose);  // body x axis
    this.tref = medianAbs(tr.T_z);
    this.thrust = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(0, 0, 0), s * 3, 0xc9303a, s * 0.6, s * 0.35);
    body.add(this.thrust);
    scene.add(body);
    this.body = body;
    this.s = s;
    const cam = new THREE.PerspectiveCamera(45, canvas.width / canvas.height, span * 0.01, span * 50);
    cam.up.set(0, 0, 1);
    this.cam = cam;
    this.azimuth = -0.9; this.elevation = 0.45;
    this.placeCamera();
    // drag to orbit about the path's centre
    let drag = null;
    this.listeners = new AbortController();
    const opt = { signal: this.listeners.signal };
    canvas.addEventListener("pointerdown", (e) => { drag = [e.clientX, e.clientY]; canvas.setPointerCapture(e.pointerId); }, opt);
    canvas.addEventListener("pointerup", () => { drag = null; }, opt);
    canvas.addEventListener("pointermove", (e) => {
      if (!drag) return;
      this.azimuth -= (e.clientX - drag[0]) * 0.01;
      this.elevation = Math.max(-1.4, Math.min(1.4, this.elevation + (e.clientY - drag[1]) * 0.01));
      drag = [e.clientX, e.clientY]; this.placeCamera(); this.draw(this.lastT);
    }, opt);
  }
  dispose() {  // the scene's buffers; the renderer and its context stay for the next replay
    this.listeners.abort();
    // geometries only: a material kept keeps its compiled shader program for the next replay
    this.scene.traverse((o) => { if (o.geometry) o.geometry.dispose(); });
  }
  setVehicleVisible(v) { this.body.visible = v; }
  placeCamera() {
    const d = this.span * 1.9, c = this.centre;
    this.cam.position.set(c.x + d * Math.cos(this.elevation) * Math.cos(this.azimuth),
                          c.y + d * Math.cos(this.elevation) * Math.sin(this.azimuth), c.z + d * Math.sin(this.elevation));
    this.cam.lookAt(c);
  }
  draw(t) {
    this.lastT = t;
    const tr = this.tr, i = lowerIndex(tr.t, t);
    this.body.position.set(tr.x[i], tr.y[i], tr.z[i]);
    this.body.quaternion.set(tr.qx[i], tr.qy[i], tr.qz[i], tr.qw[i]).normalize();  // body to world
    const len = this.s * 2.5 * Math.max(-3, Math.min(3, tr.T_z[i] / this.tref));  // hover thrust: 2.5 duct radii
    this.thrust.setDirection(new THREE.Vector3(0, 0, len >= 0 ? 1 : -1));
    this.thrust.setLength(Math.max(Math.abs(len), 1e-6), this.s * 0.6, this.s * 0.35);
    this.trail.geometry.setDrawRange(0, i + 1);
    if (this.refMarker) this.refMarker.position.set(tr.ref_x[i], tr.ref_y[i], tr.ref_z[i]);
    this.r.render(this.scene, this.cam);
  }
}

function legend(kind) {
  return el("p", { class: "meta", text: kind === "6dof"
    ? "3D, z up (drag to turn): the path of the centre of gravity (grey, blue so far), the vehicle (duct, body, green body x axis), its thrust vector T_z along the body z axis (red; the run's median thrust, about hover, is 2.5 duct radii, drawn up to 3 times that), the control point's reference (orange: dashed path, ball now)."
    : "The vertical plane: the path of the centre of gravity (grey, blue so far), the vehicle (bar with two rotors) at angle theta, its thrust u1 (red arrow; the run's median |u1|, about hover, is half the bar, drawn up to 3 times that), the set-point of the control point (orange; none when the controller tracks a velocity)." });
}

function replaySection() {
  const replays = data.replays || [];
  if (!replays.length) return;
  app.append(el("h2", { text: "Replay" }));
  if (data.kind === "campaign")
    app.append(el("p", { class: "meta", text: "Each replayed run was re-run from the controller's resolved scenario in campaign.yaml with the run's sampled values of runs.csv; its metrics were compared with the run's row." }));
  const select = el("select", { id: "replay-select" });
  replays.forEach((r, i) => select.append(el("option", { value: i, text: `${r.label} (${r.status})` })));
  const play = el("button", { id: "replay-play", text: "Play" });
  const scrub = el("input", { id: "replay-time", type: "range", min: 0, max: 1000, value: 0, step: 1 });
  const tlabel = el("span", { id: "replay-t", text: "t = 0 s" });
  const speed = el("select", { id: "replay-speed" });
  const info = el("div", { id: "replay-info", class: "meta" });
  app.append(el("div", { class: "replay-controls" }, select, play, scrub, tlabel, "speed", speed), info);
  const holder = el("div");
  app.append(holder);
  let view = null, cur = null, t = 0, playing = false, last = null, rate = 1;

  function duration() { const ts = cur.trajectory.t; return ts[ts.length - 1] - ts[0]; }
  function setT(v) {
    const ts = cur.trajectory.t;
    t = Math.max(ts[0], Math.min(ts[ts.length - 1], v));
    scrub.value = String(Math.round(1000 * (t - ts[0]) / Math.max(duration(), 1e-12)));
    tlabel.textContent = `t = ${t.toFixed(2)} s`;
    view.draw(t);
  }
  const canvases = {};  // one canvas per kind of view, kept across choices (and its WebGL context)
  function choose(i) {
    cur = replays[i];
    const kind = cur.trajectory.kind;
    if (!canvases[kind]) canvases[kind] = el("canvas", { id: "replay-view", width: 900, height: 520 });
    if (holder.firstChild !== canvases[kind]) holder.replaceChildren(canvases[kind], legend(kind));
    if (view && view.dispose) view.dispose();
    view = kind === "6dof" ? new Replay3D(canvases[kind], cur.trajectory) : new Replay2D(canvases[kind], cur.trajectory);
    const d = duration();
    speed.replaceChildren();
    const base = Math.max(1, d / 12);  // a run plays in about 12 s at 1x
    for (const f of [0.25, 0.5, 1, 2, 4]) speed.append(el("option", { value: f * base, text: `${f}\u00d7 (${Number((f * base).toPrecision(3))} s/s)` }));
    speed.value = String(base); rate = base;
    const sampled = Object.entries(cur.sampled || {}).map(([k, v]) => `${k} = ${Number(Number(v).toPrecision(4))}`).join(", ");
    info.replaceChildren(`status ${cur.status}, t_end ${cur.t_end} s${sampled ? "; sampled: " + sampled : ""}. `,
                         el("span", { class: cur.rerun_matches ? "ok" : "warn",
                                      text: data.kind !== "campaign" ? "" : cur.rerun_matches ? "Re-run metrics equal runs.csv." : "Re-run metrics differ from runs.csv (see the generator's warning)." }));
    setT(cur.trajectory.t[0]);
  }
  function frame(now) {
    if (!playing) return;
    if (last !== null) setT(t + (now - last) / 1000 * rate);
    last = now;
    const ts = cur.trajectory.t;
    if (t >= ts[ts.length - 1]) { pause(); return; }
    requestAnimationFrame(frame);
  }
  function playNow() {
    if (playing) return;
    const ts = cur.trajectory.t;
    if (t >= ts[ts.length - 1]) setT(ts[0]);  // at the end: from the start again
    playing = true; last = null; play.textContent = "Pause"; requestAnimationFrame(frame); }
  function pause() { playing = false; play.textContent = "Play"; }
  play.addEventListener("click", () => (playing ? pause() : playNow()));
  scrub.addEventListener("input", () => { pause(); const ts = cur.trajectory.t; setT(ts[0] + duration() * Number(scrub.value) / 1000); });
  select.addEventListener("change", () => { pause(); choose(Number(select.value)); });
  speed.addEventListener("change", () => { rate = Number(speed.value); });
  // a link can name the replay and the moment: report.html#replay=2&t=0.4 (t a fraction of the run)
  const hash = new URLSearchParams(location.hash.slice(1));
  const first = Math.min(replays.length - 1, Math.max(0, Number(hash.get("replay")) || 0));
  select.value = String(first);
  choose(first);
  if (hash.has("t")) { const ts = cur.trajectory.t; setT(ts[0] + duration() * Math.min(1, Math.max(0, Number(hash.get("t")) || 0))); }
  // for scripted use (tests/report): choose a replay, seek, play, pause
  window.vtolkitReport = {
    choose: (i) => { pause(); select.value = String(i); choose(i); },
    seek: (v) => { pause(); setT(v); return t; },
    play: playNow, pause, time: () => t, replays: replays.length,
    showVehicle: (v) => { view.setVehicleVisible(v); view.draw(t); },
    range: () => [cur.trajectory.t[0], cur.trajectory.t[cur.trajectory.t.length - 1]],
  };
}

header();
replaySection();
if (data.kind === "campaign") { campaignSummary(); histograms(); } else runSummary();
app.append(el("p", { class: "meta", text: "Written by vtolkit report (docs/report.md)." + (has3d ? ` The 3D replay uses three.js r${THREE.REVISION} (MIT licence, inlined).` : "") }));
document.body.dataset.ready = "1";
