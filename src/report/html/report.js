// hatbox report: sortable and filterable tables, the interactive spheres, and a self-test
// (index.html#selftest) that exercises them and writes a JSON verdict into #selftest-result.
// Plain JavaScript, no library, no network.
"use strict";
(function () {
  // ---- tables: click a header to sort by it (numbers by data-v, else text) ----
  function cellKey(td) {
    const v = td.getAttribute("data-v");
    if (v !== null && v !== "") return { n: parseFloat(v) };
    return { s: td.textContent.trim().toLowerCase() };
  }
  function compare(a, b) {
    if (a.n !== undefined && b.n !== undefined) return a.n - b.n;
    if (a.n !== undefined) return -1;
    if (b.n !== undefined) return 1;
    return a.s < b.s ? -1 : a.s > b.s ? 1 : 0;
  }
  function sortBy(th) {
    const table = th.closest("table");
    const col = Array.prototype.indexOf.call(th.parentNode.children, th);
    const up = th.getAttribute("aria-sort") !== "ascending";
    table.querySelectorAll("th").forEach((h) => h.removeAttribute("aria-sort"));
    th.setAttribute("aria-sort", up ? "ascending" : "descending");
    const body = table.tBodies[0];
    const rows = Array.from(body.rows);
    rows.sort((r1, r2) => {
      const c = compare(cellKey(r1.cells[col]), cellKey(r2.cells[col]));
      return up ? c : -c;
    });
    rows.forEach((r) => body.appendChild(r));
  }
  document.querySelectorAll("table.sortable th").forEach((th) => {
    th.addEventListener("click", () => sortBy(th));
  });

  // ---- filters: outcome, kind, subject over every unit's rows ----
  const fOutcome = document.getElementById("f-outcome");
  const fKind = document.getElementById("f-kind");
  const fSubject = document.getElementById("f-subject");
  function applyFilters() {
    const o = fOutcome ? fOutcome.value : "";
    const k = fKind ? fKind.value : "";
    const s = fSubject ? fSubject.value.trim().toLowerCase() : "";
    let shown = 0;
    document.querySelectorAll("details.unit").forEach((d) => {
      let n = 0;
      d.querySelectorAll("tbody tr").forEach((tr) => {
        const ok =
          (!o || tr.dataset.outcome === o || tr.dataset.status === o) &&
          (!k || tr.dataset.kind === k) &&
          (!s || tr.dataset.subject.toLowerCase().indexOf(s) >= 0);
        tr.hidden = !ok;
        if (ok) n++;
      });
      d.hidden = n === 0;
      const c = d.querySelector(".shown");
      if (c) c.textContent = n + " shown";
      shown += n;
    });
    const total = document.getElementById("f-count");
    if (total) total.textContent = shown + " rows shown";
  }
  [fOutcome, fKind].forEach((e) => e && e.addEventListener("change", applyFilters));
  if (fSubject) fSubject.addEventListener("input", applyFilters);

  // ---- spheres ----
  // The view grid of src/report/html/sphere.rs: face f has coordinate k = f >> 1 at +1 (f
  // even) or -1 (f odd); quad (i, j) spans u on (k + 1) % 3 and v on (k + 2) % 3.
  function facePoint(f, u, v) {
    const k = f >> 1, p = [0, 0, 0];
    p[k] = f & 1 ? -1 : 1;
    p[(k + 1) % 3] = u;
    p[(k + 2) % 3] = v;
    const n = Math.hypot(p[0], p[1], p[2]);
    return [p[0] / n, p[1] / n, p[2] / n];
  }
  function quadOf(d, n) {
    let k = 0;
    for (let a = 1; a < 3; a++) if (Math.abs(d[a]) > Math.abs(d[k])) k = a;
    const f = 2 * k + (d[k] < 0 ? 1 : 0), m = Math.abs(d[k]);
    const c = (x) => Math.min(n - 1, Math.floor(((x / m + 1) / 2) * n));
    return (f * n + c(d[(k + 2) % 3])) * n + c(d[(k + 1) % 3]);
  }
  function colour(t) {
    // t in [-1, 1]: blue through white to red.
    t = Math.max(-1, Math.min(1, t));
    const a = Math.abs(t);
    const far = t < 0 ? [33, 102, 172] : [178, 24, 43];
    const c = far.map((x) => Math.round(255 + (x - 255) * a));
    return "rgb(" + c.join(",") + ")";
  }
  function Sphere(canvas, data) {
    this.canvas = canvas;
    this.data = data;
    this.yaw = 0.6;
    this.pitch = 0.35;
    this.mode = "residual";
    const q = data.o.length;
    this.res = new Float64Array(q);
    this.lr = new Float64Array(q);
    let rmax = 2, lmax = Math.log(1.5);
    for (let i = 0; i < q; i++) {
      const o = data.o[i], e = data.e[i];
      this.res[i] = e > 0 ? (o - e) / Math.sqrt(e) : NaN;
      this.lr[i] = e > 0 && o > 0 ? Math.log(o / e) : e > 0 ? -Infinity : NaN;
      if (isFinite(this.res[i])) rmax = Math.max(rmax, Math.abs(this.res[i]));
      if (isFinite(this.lr[i])) lmax = Math.max(lmax, Math.abs(this.lr[i]));
    }
    this.rmax = rmax;
    this.lmax = lmax;
    this.corners = [];
    const n = data.n;
    for (let f = 0; f < 6; f++)
      for (let j = 0; j < n; j++)
        for (let i = 0; i < n; i++) {
          const u0 = -1 + (2 * i) / n, u1 = -1 + (2 * (i + 1)) / n;
          const v0 = -1 + (2 * j) / n, v1 = -1 + (2 * (j + 1)) / n;
          this.corners.push([facePoint(f, u0, v0), facePoint(f, u1, v0), facePoint(f, u1, v1), facePoint(f, u0, v1)]);
        }
    this.draw();
  }
  Sphere.prototype.view = function (p) {
    const cy = Math.cos(this.yaw), sy = Math.sin(this.yaw);
    const x = cy * p[0] - sy * p[1], y = sy * p[0] + cy * p[1], z = p[2];
    const X = x, Y = z, Z = -y;
    const cp = Math.cos(this.pitch), sp = Math.sin(this.pitch);
    return [X, Y * cp - Z * sp, Y * sp + Z * cp];
  };
  Sphere.prototype.unview = function (X, Y, Z) {
    const cp = Math.cos(this.pitch), sp = Math.sin(this.pitch);
    const Y1 = Y * cp + Z * sp, Z1 = -Y * sp + Z * cp;
    const x = X, y = -Z1, z = Y1;
    const cy = Math.cos(this.yaw), sy = Math.sin(this.yaw);
    return [cy * x + sy * y, -sy * x + cy * y, z];
  };
  Sphere.prototype.value = function (i) {
    if (this.mode === "ratio") {
      const l = this.lr[i];
      return isNaN(l) ? NaN : l === -Infinity ? -1 : l / this.lmax;
    }
    const r = this.res[i];
    return isNaN(r) ? NaN : r / this.rmax;
  };
  Sphere.prototype.draw = function () {
    const c = this.canvas, g = c.getContext("2d");
    const w = c.width, h = c.height, r = Math.min(w, h) / 2 - 4;
    const cx = w / 2, cy = h / 2;
    g.clearRect(0, 0, w, h);
    g.fillStyle = "#eee";
    g.beginPath();
    g.arc(cx, cy, r, 0, 2 * Math.PI);
    g.fill();
    for (let i = 0; i < this.corners.length; i++) {
      const v = this.corners[i].map((p) => this.view(p));
      if (v[0][2] + v[1][2] + v[2][2] + v[3][2] <= 0) continue;
      const t = this.value(i);
      g.fillStyle = isNaN(t) ? "#bbb" : colour(t);
      g.strokeStyle = g.fillStyle;
      g.beginPath();
      v.forEach((p, k) => (k ? g.lineTo : g.moveTo).call(g, cx + p[0] * r, cy - p[1] * r));
      g.closePath();
      g.fill();
      g.stroke();
    }
    c.dataset.yaw = this.yaw.toFixed(4);
    c.dataset.pitch = this.pitch.toFixed(4);
  };
  Sphere.prototype.quadAt = function (px, py) {
    const c = this.canvas, rect = c.getBoundingClientRect();
    const sx = ((px - rect.left) / rect.width) * c.width, sy = ((py - rect.top) / rect.height) * c.height;
    const r = Math.min(c.width, c.height) / 2 - 4;
    const X = (sx - c.width / 2) / r, Y = -(sy - c.height / 2) / r;
    const q = X * X + Y * Y;
    if (q > 1) return -1;
    return quadOf(this.unview(X, Y, Math.sqrt(1 - q)), this.data.n);
  };
  Sphere.prototype.describe = function (i) {
    const d = this.data, fmt = (x) => (Math.abs(x) >= 1e5 || (x !== 0 && Math.abs(x) < 1e-3) ? x.toExponential(3) : +x.toPrecision(5));
    const sr = d.sr[i] < 0 ? "unknown" : d.sr[i].toExponential(3) + " sr";
    return "observed " + d.o[i] + ", expected " + fmt(d.e[i]) + ", residual (O-E)/sqrt(E) " +
      (isNaN(this.res[i]) ? "-" : fmt(this.res[i])) + ", O/E " + (d.e[i] > 0 ? fmt(d.o[i] / d.e[i]) : "-") +
      ", solid angle " + sr + " (" + d.k[i] + (d.k[i] === 1 ? " cell" : " cells") + " of " + d.binning + ")";
  };
  function startSphere(canvas) {
    const src = document.getElementById(canvas.dataset.json);
    if (!src) return null;
    const s = new Sphere(canvas, JSON.parse(src.textContent));
    const tip = document.getElementById(canvas.dataset.tip);
    let drag = null;
    canvas.addEventListener("mousedown", (e) => {
      drag = { x: e.clientX, y: e.clientY, yaw: s.yaw, pitch: s.pitch };
      e.preventDefault();
    });
    window.addEventListener("mouseup", () => (drag = null));
    window.addEventListener("mousemove", (e) => {
      if (drag) {
        s.yaw = drag.yaw + (e.clientX - drag.x) * 0.01;
        s.pitch = Math.max(-1.55, Math.min(1.55, drag.pitch + (e.clientY - drag.y) * 0.01));
        s.draw();
      } else if (e.target === canvas && tip) {
        const q = s.quadAt(e.clientX, e.clientY);
        tip.textContent = q < 0 ? "" : s.describe(q);
      }
    });
    const mode = document.getElementById(canvas.dataset.mode);
    if (mode)
      mode.addEventListener("change", () => {
        s.mode = mode.value;
        s.draw();
      });
    if (tip)
      tip.textContent = "Colour scale: residual from -" + s.rmax.toPrecision(3) + " to +" + s.rmax.toPrecision(3) +
        "; O/E from " + Math.exp(-s.lmax).toPrecision(3) + " to " + Math.exp(s.lmax).toPrecision(3) + ".";
    canvas.sphere = s;
    return s;
  }
  const spheres = [];
  // A sphere is drawn when its unit is first opened, so a folded page costs nothing.
  document.querySelectorAll("canvas.sphere").forEach((c) => {
    const d = c.closest("details");
    const go = () => {
      if (!c.sphere) {
        const s = startSphere(c);
        if (s) spheres.push(s);
      }
    };
    if (!d || d.open) go();
    else d.addEventListener("toggle", go);
  });

  // A link to a unit (#unit-NAME) opens its section.
  function openHash() {
    const id = decodeURIComponent(location.hash.slice(1));
    const e = id && id !== "selftest" ? document.getElementById(id) : null;
    if (e && e.tagName === "DETAILS") {
      e.open = true;
      e.scrollIntoView();
    }
  }
  window.addEventListener("hashchange", openHash);
  openHash();

  // ---- self-test ----
  if (location.hash !== "#selftest" && location.search.indexOf("selftest=1") < 0) return;
  // After the load event, so that every image has loaded (or failed) before it is checked:
  // the script runs while the page's pictures may still be arriving.
  if (document.readyState === "complete") selftest();
  else window.addEventListener("load", selftest);
  function selftest() {
    const out = { errors: [] };
    function overlaps(rects) {
      const bad = [];
      for (let i = 0; i < rects.length; i++)
        for (let j = i + 1; j < rects.length; j++) {
          const a = rects[i].r, b = rects[j].r;
          if (a.left < b.right - 0.5 && b.left < a.right - 0.5 && a.top < b.bottom - 0.5 && b.top < a.bottom - 0.5)
            bad.push(rects[i].t + " | " + rects[j].t);
        }
      return bad;
    }
    try {
      document.querySelectorAll("details").forEach((d) => {
        d.open = true;
        d.dispatchEvent(new Event("toggle"));
      });
      out.cards = document.querySelectorAll(".card").length;
      out.card_pictures = document.querySelectorAll(".card .picture > *").length;
      out.charts = document.querySelectorAll("figure.chart").length;
      out.images = document.images.length;
      out.overlaps = [];
      // Each chart by id: how many text labels it shows (so a chart that lost its labels, or
      // was drawn empty, is seen), then every pair of them that overlaps.
      out.chart_labels = {};
      document.querySelectorAll("figure.chart").forEach((fig) => {
        const rects = Array.from(fig.querySelectorAll("text"))
          .map((t) => ({ t: t.textContent, r: t.getBoundingClientRect() }))
          .filter((x) => x.r.width > 0 && x.r.height > 0);
        out.chart_labels[fig.id] = rects.length;
        overlaps(rects).forEach((o) => out.overlaps.push(fig.id + ": " + o));
      });
      // The card pictures drawn as images: their files.
      out.card_images = Array.from(document.querySelectorAll(".card .picture img")).map((i) => i.getAttribute("src"));
      out.card_images_loaded = Array.from(document.querySelectorAll(".card .picture img")).every((i) => i.complete && i.naturalWidth > 0);
      // Which units have an interactive sphere.
      out.sphere_units = Array.from(document.querySelectorAll("canvas.sphere")).map((c) => {
        const d = c.closest("details.unit");
        return d ? d.id : "";
      });
      // Sort: the first unit table with two or more numbers in its samples column.
      out.sorted = false;
      const th = Array.from(document.querySelectorAll("table.sortable th.num")).find((h) => h.closest("table").tBodies[0].rows.length > 1);
      if (th) {
        const col = Array.prototype.indexOf.call(th.parentNode.children, th);
        const vals = () => Array.from(th.closest("table").tBodies[0].rows).map((r) => parseFloat(r.cells[col].getAttribute("data-v"))).filter((x) => !isNaN(x));
        th.click();
        const a = vals();
        th.click();
        const b = vals();
        const asc = a.every((x, i) => i === 0 || a[i - 1] <= x);
        const desc = b.every((x, i) => i === 0 || b[i - 1] >= x);
        out.sorted = a.length > 1 && asc && desc;
        out.sort_column = th.textContent;
      }
      // Filter: by the first kind, then every shown row is of it and some are hidden.
      out.filtered = false;
      if (fKind && fKind.options.length > 2) {
        fKind.value = fKind.options[1].value;
        fKind.dispatchEvent(new Event("change"));
        const rows = Array.from(document.querySelectorAll("details.unit tbody tr"));
        const shown = rows.filter((r) => !r.hidden && !r.closest("details").hidden);
        out.filtered = shown.length > 0 && shown.length < rows.length && shown.every((r) => r.dataset.kind === fKind.value);
        fKind.value = "";
        fKind.dispatchEvent(new Event("change"));
        out.unfiltered = rows.every((r) => !r.hidden);
      }
      // Drag the first sphere and hover over its centre.
      out.spheres = document.querySelectorAll("canvas.sphere").length;
      out.dragged = false;
      out.hover = "";
      const c = document.querySelector("canvas.sphere");
      if (c && c.sphere) {
        c.scrollIntoView();
        const before = c.toDataURL();
        const yaw = c.dataset.yaw;
        const r = c.getBoundingClientRect();
        const x = r.left + r.width / 2, y = r.top + r.height / 2;
        c.dispatchEvent(new MouseEvent("mousedown", { clientX: x, clientY: y, bubbles: true }));
        window.dispatchEvent(new MouseEvent("mousemove", { clientX: x + 80, clientY: y + 20, bubbles: true }));
        window.dispatchEvent(new MouseEvent("mouseup", { clientX: x + 80, clientY: y + 20, bubbles: true }));
        out.dragged = c.dataset.yaw !== yaw && c.toDataURL() !== before;
        c.dispatchEvent(new MouseEvent("mousemove", { clientX: x, clientY: y, bubbles: true }));
        const tip = document.getElementById(c.dataset.tip);
        out.hover = tip ? tip.textContent : "";
      }
      // Nothing on the page points at the network.
      out.network = [];
      document.querySelectorAll("*").forEach((e) => {
        for (const a of e.attributes) {
          if (/^\s*(https?:)?\/\//i.test(a.value) && /^(src|href|xlink:href|action|data|poster|srcset)$/i.test(a.name))
            out.network.push(e.tagName + " " + a.name + "=" + a.value);
        }
      });
      performance.getEntriesByType("resource").forEach((e) => {
        if (!/^file:/.test(e.name)) out.network.push("request " + e.name);
      });
    } catch (e) {
      out.errors.push(String(e && e.stack ? e.stack : e));
    }
    const pre = document.createElement("pre");
    pre.id = "selftest-result";
    pre.textContent = JSON.stringify(out);
    document.body.appendChild(pre);
  }
})();
