// shapeplan's animated view: the data above (channels delta-encoded as integers) drawn on one
// canvas, side view (x-z) above, top view (x-y) below. Each frame repaints only the canvas
// (the static floor and full paths come from an off-screen copy) and a few readout cells.
(function () {
  'use strict';
  var D = JSON.parse(document.getElementById('data').textContent);
  function dec(s, scale) {
    var parts = s.length ? s.split(',') : [];
    var out = new Float64Array(parts.length), acc = 0;
    for (var i = 0; i < parts.length; i++) { acc += +parts[i]; out[i] = acc * scale; }
    return out;
  }
  var P = D.scale.position, A = D.scale.angle;
  var t = dec(D.t, D.scale.time), n = t.length, T = n ? t[n - 1] : 0;
  var shapes = D.shapes.map(function (s) {
    return { kind: s.kind, part: s.part, r: s.r, hl: s.hl, top: s.top,
      pts: s.pts.map(function (p) { return [dec(p[0], P), dec(p[1], P), dec(p[2], P)]; }) };
  });
  function axes(list) { return list ? list.map(function (c) { return dec(c, P); }) : null; }
  var paths = { desired: axes(D.paths.desired), planned: axes(D.paths.planned), actual: axes(D.paths.actual) };
  var coords = D.coords.map(function (c) { c.v = dec(c.q, c.unit === 'rad' ? A : P); return c; });
  var comp = D.comp ? D.comp.map(function (c) { c.v = dec(c.q, A); return c; }) : null;
  var torque = D.torque ? D.torque.map(function (c) { c.v = dec(c.q, D.scale.torque); return c; }) : null;

  // Extent of everything drawn, over the whole motion.
  var lo = [Infinity, Infinity, D.floor], hi = [-Infinity, -Infinity, D.floor];
  shapes.forEach(function (s) {
    var pad = s.r || 0;
    s.pts.forEach(function (p) {
      for (var a = 0; a < 3; a++) for (var k = 0; k < n; k++) {
        lo[a] = Math.min(lo[a], p[a][k] - pad); hi[a] = Math.max(hi[a], p[a][k] + pad);
      }
    });
  });
  ['desired', 'planned', 'actual'].forEach(function (w) {
    var c = paths[w]; if (!c) return;
    for (var a = 0; a < c.length; a++) for (var k = 0; k < n; k++) {
      lo[a] = Math.min(lo[a], c[a][k]); hi[a] = Math.max(hi[a], c[a][k]);
    }
  });
  // The map's obstacles (a navigation's map.json): rectangles in (x, y), of a height or of full
  // height (null), inside the extent; finite heights shaded lighter the lower they are.
  var obstacles = D.obstacles || [];
  var heights = obstacles.map(function (o) { return o.height; }).filter(function (h) { return h !== null; });
  var hmin = Math.min.apply(null, heights.concat([Infinity])), hmax = Math.max.apply(null, heights.concat([-Infinity]));
  obstacles.forEach(function (o) {
    lo[0] = Math.min(lo[0], o.min[0]); hi[0] = Math.max(hi[0], o.max[0]);
    lo[1] = Math.min(lo[1], o.min[1]); hi[1] = Math.max(hi[1], o.max[1]);
    if (o.height !== null) hi[2] = Math.max(hi[2], D.floor + o.height);
    var g = o.height === null ? 0x4d : Math.round(0xc8 - (hmax > hmin ? (o.height - hmin) / (hmax - hmin) : 1) * (0xc8 - 0x8c));
    o.fill = 'rgb(' + g + ',' + g + ',' + g + ')';
  });
  if (D.nx < 2) { lo[1] = Math.min(lo[1], -0.5); hi[1] = Math.max(hi[1], 0.5); }
  for (var a = 0; a < 3; a++) { if (!(hi[a] > lo[a])) { lo[a] = -0.5; hi[a] = 0.5; } }

  var canvas = document.getElementById('view'), ctx = canvas.getContext('2d');
  var W = 0, H = 0, side = null, top = null, background = null;
  // A view maps world (u, v) to pixels: px = ox + s u, py = oy - s v.
  function fit(x0, y0, w, h, ulo, uhi, vlo, vhi) {
    var m = 0.06, du = (uhi - ulo) * (1 + 2 * m), dv = (vhi - vlo) * (1 + 2 * m);
    var s = Math.min(w / du, h / dv);
    var ox = x0 + (w - s * (uhi - ulo)) / 2 - s * ulo;
    var oy = y0 + h - (h - s * (vhi - vlo)) / 2 + s * vlo;
    return { s: s, ox: ox, oy: oy, x0: x0, y0: y0, w: w, h: h };
  }
  function layout() {
    var dpr = window.devicePixelRatio || 1;
    W = canvas.clientWidth; H = canvas.clientHeight;
    canvas.width = Math.round(W * dpr); canvas.height = Math.round(H * dpr);
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    // The side view's height follows the width unless the window is short, so one layout
    // serves windows of one width whatever their height (headless runs differ in height).
    var hs = Math.min(Math.round(H * 0.6), Math.round(W * 0.4));
    side = fit(0, 0, W, hs, lo[0], hi[0], lo[2], hi[2]);
    // The top view's height likewise follows the width unless the window is short.
    top = fit(0, hs, W, Math.min(H - hs, Math.round(W * 0.5)), lo[0], hi[0], lo[1], hi[1]);
    // The side view's map, for tests and tools: page pixels of world (x, z).
    var r = canvas.getBoundingClientRect();
    document.body.setAttribute('data-side', [side.s, side.ox + r.left, side.oy + r.top].join(','));
    document.body.setAttribute('data-side-rect', [r.left, r.top, W, hs].join(','));
    // The top view's map and each obstacle's rectangle as drawn, page pixels (left, top, right,
    // bottom), for tests and tools.
    document.body.setAttribute('data-top', [top.s, top.ox + r.left, top.oy + r.top].join(','));
    document.body.setAttribute('data-obstacles', obstacles.map(function (o) {
      return [X(top, o.min[0]) + r.left, Y(top, o.max[1]) + r.top, X(top, o.max[0]) + r.left, Y(top, o.min[1]) + r.top]
        .map(function (x) { return x.toFixed(2); }).join(',');
    }).join(';'));
    document.body.setAttribute('data-extent', lo.concat(hi).map(function (x) { return x.toFixed(3); }).join(','));
    background = document.createElement('canvas');
    background.width = canvas.width; background.height = canvas.height;
    var b = background.getContext('2d');
    b.setTransform(dpr, 0, 0, dpr, 0, 0);
    drawBackground(b);
  }
  function X(v, u) { return v.ox + v.s * u; }
  function Y(v, w) { return v.oy - v.s * w; }
  function polyline(g, v, us, ws, k0, k1) {
    g.beginPath();
    for (var k = k0; k <= k1; k++) {
      var x = X(v, us[k]), y = Y(v, ws ? ws[k] : 0);
      if (k === k0) g.moveTo(x, y); else g.lineTo(x, y);
    }
    g.stroke();
  }
  var colours = { desired: '#888888', planned: '#1f77b4', actual: '#d62728' };
  function drawBackground(g) {
    g.fillStyle = '#ffffff'; g.fillRect(0, 0, W, H);
    g.fillStyle = '#f3f0ea';
    g.fillRect(0, Y(side, D.floor), W, side.h - Y(side, D.floor));
    g.strokeStyle = '#555'; g.lineWidth = 1.5;
    g.beginPath(); g.moveTo(0, Y(side, D.floor)); g.lineTo(W, Y(side, D.floor)); g.stroke();
    g.strokeStyle = '#ddd'; g.lineWidth = 1;
    g.beginPath(); g.moveTo(0, top.y0 + 0.5); g.lineTo(W, top.y0 + 0.5); g.stroke();
    g.fillStyle = '#666'; g.font = '12px sans-serif';
    g.fillText('side view (x, z)', 8, 16); g.fillText('top view (x, y)', 8, top.y0 + 16);
    // 1 m grid in the top view.
    g.strokeStyle = '#eee';
    for (var gx = Math.floor(lo[0]); gx <= hi[0] + 1; gx++) {
      g.beginPath(); g.moveTo(X(top, gx), top.y0); g.lineTo(X(top, gx), top.y0 + top.h); g.stroke();
    }
    // The obstacles: in the top view as they are; in the side view (every y at once, faint)
    // from the floor to their height, a full-height one to the view's top.
    obstacles.forEach(function (o) {
      g.fillStyle = o.fill;
      g.fillRect(X(top, o.min[0]), Y(top, o.max[1]), top.s * (o.max[0] - o.min[0]), top.s * (o.max[1] - o.min[1]));
      var yt = o.height === null ? side.y0 : Y(side, D.floor + o.height);
      g.globalAlpha = 0.25;
      g.fillRect(X(side, o.min[0]), yt, side.s * (o.max[0] - o.min[0]), Y(side, D.floor) - yt);
      g.globalAlpha = 1;
    });
    ['desired', 'planned', 'actual'].forEach(function (w) {
      var c = paths[w]; if (!c || n === 0) return;
      g.strokeStyle = colours[w]; g.globalAlpha = 0.3; g.lineWidth = 1.5;
      g.setLineDash(w === 'desired' ? [6, 4] : []);
      polyline(g, top, c[0], c[1], 0, n - 1);
      g.setLineDash([]); g.globalAlpha = 1;
    });
  }
  function hull(points) {
    points.sort(function (a, b) { return a[0] - b[0] || a[1] - b[1]; });
    function cross(o, a, b) { return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]); }
    var lower = [], upper = [];
    points.forEach(function (p) {
      while (lower.length >= 2 && cross(lower[lower.length - 2], lower[lower.length - 1], p) <= 0) lower.pop();
      lower.push(p);
    });
    for (var i = points.length - 1; i >= 0; i--) {
      var p = points[i];
      while (upper.length >= 2 && cross(upper[upper.length - 2], upper[upper.length - 1], p) <= 0) upper.pop();
      upper.push(p);
    }
    return lower.slice(0, -1).concat(upper.slice(0, -1));
  }
  function fillPoly(v, pts, j) {
    var h = hull(pts.map(function (p) { return [X(v, p[0]), Y(v, p[j])]; }));
    ctx.beginPath();
    h.forEach(function (p, i) { if (i === 0) ctx.moveTo(p[0], p[1]); else ctx.lineTo(p[0], p[1]); });
    ctx.closePath(); ctx.fill(); ctx.stroke();
  }
  var fills = { ground: '#1f77b4', lean: '#ff7f0e', other: '#2ca02c' };
  function at(s, i, k) { return [s.pts[i][0][k], s.pts[i][1][k], s.pts[i][2][k]]; }
  function sub(a, b) { return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]; }
  function drawShape(v, j, s, k) {
    ctx.fillStyle = fills[s.part]; ctx.strokeStyle = '#333'; ctx.lineWidth = 1;
    var c = at(s, 0, k);
    if (s.kind === 'sphere') {
      ctx.beginPath(); ctx.arc(X(v, c[0]), Y(v, c[j]), v.s * s.r, 0, 2 * Math.PI); ctx.fill(); ctx.stroke();
    } else if (s.kind === 'link') {
      var e = at(s, 1, k);
      ctx.lineCap = 'round'; ctx.strokeStyle = fills[s.part]; ctx.lineWidth = Math.max(2, 2 * v.s * s.r);
      ctx.beginPath(); ctx.moveTo(X(v, c[0]), Y(v, c[j])); ctx.lineTo(X(v, e[0]), Y(v, e[j])); ctx.stroke();
    } else if (s.kind === 'box') {
      var u = sub(at(s, 1, k), c), w = sub(at(s, 2, k), c), z = sub(at(s, 3, k), c), pts = [];
      [-1, 1].forEach(function (a) { [-1, 1].forEach(function (b) { [-1, 1].forEach(function (d) {
        pts.push([c[0] + a * u[0] + b * w[0] + d * z[0], c[1] + a * u[1] + b * w[1] + d * z[1], c[2] + a * u[2] + b * w[2] + d * z[2]]);
      }); }); });
      fillPoly(v, pts, j);
    } else if (s.kind === 'cylinder') {
      var h = sub(at(s, 1, k), c), e1 = sub(at(s, 2, k), c);
      var e2 = [h[1] * e1[2] - h[2] * e1[1], h[2] * e1[0] - h[0] * e1[2], h[0] * e1[1] - h[1] * e1[0]];
      var l = Math.hypot(e2[0], e2[1], e2[2]) || 1, pts = [];
      e2 = e2.map(function (x) { return x / l * s.r; });
      for (var q = 0; q < 24; q++) {
        var ca = Math.cos(q * Math.PI / 12), sa = Math.sin(q * Math.PI / 12);
        [-1, 1].forEach(function (sg) {
          pts.push([0, 1, 2].map(function (a) { return c[a] + sg * h[a] + ca * e1[a] + sa * e2[a]; }));
        });
      }
      fillPoly(v, pts, j);
      var rim = at(s, 2, k);
      ctx.strokeStyle = '#fff'; ctx.lineWidth = 2;
      ctx.beginPath(); ctx.moveTo(X(v, c[0]), Y(v, c[j])); ctx.lineTo(X(v, rim[0]), Y(v, rim[j])); ctx.stroke();
    }
  }
  function dot(v, p, j, colour) {
    ctx.fillStyle = colour; ctx.beginPath(); ctx.arc(X(v, p[0]), Y(v, p[j]), 3, 0, 2 * Math.PI); ctx.fill();
  }
  // Side view: the ball or wheel in front; top view: the body and arms above the ball.
  var order = { other: 0, lean: 1, ground: 2 };
  var sorted = shapes.slice().sort(function (a, b) { return order[a.part] - order[b.part]; });
  var fromAbove = sorted.slice().reverse();
  function drawRobot(v, j, k) {
    (j === 1 ? fromAbove : sorted).forEach(function (s) { drawShape(v, j, s, k); });
  }
  function index(time) {
    if (n === 0) return 0;
    var a = 0, b = n - 1;
    while (b - a > 1) { var m = (a + b) >> 1; if (t[m] <= time) a = m; else b = m; }
    return Math.abs(t[b] - time) < Math.abs(time - t[a]) ? b : a;
  }
  function draw(k) {
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.drawImage(background, 0, 0);
    var dpr = window.devicePixelRatio || 1;
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    // Paths so far (top view) and where each is now (side view, on the floor).
    ['desired', 'planned', 'actual'].forEach(function (w) {
      var c = paths[w]; if (!c || n === 0) return;
      ctx.strokeStyle = colours[w]; ctx.lineWidth = 2.5; ctx.setLineDash(w === 'desired' ? [6, 4] : []);
      polyline(ctx, top, c[0], c[1], 0, k);
      ctx.setLineDash([]);
      ctx.fillStyle = colours[w];
      var x = X(side, c[0][k]), y = Y(side, D.floor);
      ctx.beginPath(); ctx.moveTo(x, y); ctx.lineTo(x - 6, y + 10); ctx.lineTo(x + 6, y + 10); ctx.closePath(); ctx.fill();
    });
    drawRobot(top, 1, k);
    drawRobot(side, 2, k);
    // Markers a test can find: the ground reference's centre and the lean body's top.
    var g = shapes.filter(function (s) { return s.part === 'ground'; })[0];
    if (g) dot(side, at(g, 0, k), 2, '#00ffff');
    var b = shapes.filter(function (s) { return s.part === 'lean' && s.kind === 'link'; })[0];
    if (b) dot(side, at(b, b.top, k), 2, '#ff00ff');
  }
  function deg(x) { return (x * 180 / Math.PI).toFixed(2) + '\u00b0'; }
  function row(table, label) {
    var tr = table.insertRow(), a = tr.insertCell(), v = tr.insertCell(), c = tr.insertCell();
    a.textContent = label; v.className = 'v'; return { v: v, c: c };
  }
  var cells = [];
  var state = document.getElementById('state');
  var clockRow = row(state, 'time');
  // The world position shown: simulated if there is one, else planned.
  var where = paths.actual || paths.planned;
  var whereRows = where.map(function (c, a) { return row(state, ['x', 'y'][a] + ' world'); });
  coords.forEach(function (c) {
    var r = row(state, c.name);
    var note = [];
    if (c.bound != null) note.push('linear \u2264 ' + c.bound + '\u00b0');
    if (c.floor != null) note.push('floor ' + c.floor + '\u00b0');
    r.c.textContent = note.join(', ');
    cells.push({ c: c, r: r });
  });
  var compCells = [], torqueCells = [];
  if (comp) comp.forEach(function (c) { compCells.push({ c: c, r: row(document.getElementById('comp'), c.name) }); });
  else { document.getElementById('comp-title').style.display = 'none'; }
  if (torque) torque.forEach(function (c) { torqueCells.push({ c: c, r: row(document.getElementById('torque'), 'tau ' + c.name) }); });
  else { document.getElementById('torque-title').style.display = 'none'; }
  if (!paths.actual) {
    document.getElementById('key-actual').style.display = 'none';
    document.getElementById('key-actual-text').style.display = 'none';
  }
  document.getElementById('name').textContent = D.title + ' \u2014 ' + D.system + ' (' + D.kind + ')';
  function readouts(k) {
    clockRow.v.textContent = (n ? t[k] : 0).toFixed(3) + ' s';
    whereRows.forEach(function (r, a) { r.v.textContent = where[a][k].toFixed(4) + ' m'; });
    cells.forEach(function (e) {
      var x = e.c.v[k];
      if (e.c.unit === 'rad') {
        e.r.v.textContent = deg(x);
        var over = (e.c.bound != null && Math.abs(x) * 180 / Math.PI > e.c.bound) ||
          (e.c.floor != null && Math.abs(x) * 180 / Math.PI > e.c.floor);
        e.r.v.className = over ? 'v over' : 'v';
      } else {
        e.r.v.textContent = x.toFixed(4) + ' ' + e.c.unit;
      }
    });
    compCells.forEach(function (e) { e.r.v.textContent = deg(e.c.v[k]); });
    torqueCells.forEach(function (e) { e.r.v.textContent = e.c.v[k].toFixed(3); });
  }
  var slider = document.getElementById('slider'), clock = document.getElementById('clock');
  var playBtn = document.getElementById('play'), speed = document.getElementById('speed');
  slider.max = String(T);
  var now = 0, playing = false, last = null;
  function show(time) {
    now = Math.max(0, Math.min(T, time));
    var k = index(now);
    draw(k); readouts(k);
    slider.value = String(now);
    clock.textContent = 't = ' + now.toFixed(3) + ' s';
  }
  function tick(ts) {
    if (!playing) return;
    if (last !== null) now += (ts - last) / 1000 * (+speed.value);
    last = ts;
    if (now >= T) { now = T; playing = false; playBtn.textContent = 'Play'; }
    show(now);
    if (playing) requestAnimationFrame(tick);
  }
  function play(on) {
    playing = on; last = null; playBtn.textContent = on ? 'Pause' : 'Play';
    if (on) { if (now >= T) now = 0; requestAnimationFrame(tick); }
  }
  playBtn.addEventListener('click', function () { play(!playing); });
  slider.addEventListener('input', function () { play(false); show(+slider.value); });
  function fragment() {
    var m = /(?:^#|&)t=([0-9.eE+-]+)/.exec(location.hash);
    return m && isFinite(+m[1]) ? +m[1] : null;
  }
  window.addEventListener('hashchange', function () { var f = fragment(); if (f !== null) { play(false); show(f); } });
  window.addEventListener('resize', function () { layout(); show(now); });
  layout();
  var f = fragment();
  show(f === null ? 0 : f);
  if (window.viewErrors.length === 0) document.body.setAttribute('data-status', 'ok');
  if (f === null) play(true);
})();
