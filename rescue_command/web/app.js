// The status page: draws the mission from /api/v1/status and keeps it live through /api/v1/events (server-sent
// events; the browser reconnects by itself). A commander's token (kept in this tab only) allows Confirm / Discard.
"use strict";

const canvas = document.getElementById("map");
const ctx = canvas.getContext("2d");
const COLOURS = ["#e03c3c", "#2ca02c", "#3c78ff", "#ff9f00", "#c83cc8", "#17becf", "#8c564b", "#7f7f7f"];
const STATES = ["to review", "confirmed", "discarded"];
let mapImage = null, mapVersion = null, loading = false, view = null;
window.rescueStatus = null;

// The world (map frame, m; x east, y north) to canvas pixels, fitted to the map or to what there is to show.
function fit(status) {
  let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
  const add = (x, y) => { x0 = Math.min(x0, x); y0 = Math.min(y0, y); x1 = Math.max(x1, x); y1 = Math.max(y1, y); };
  if (status.map) {
    add(status.map.origin[0], status.map.origin[1]);
    add(status.map.origin[0] + status.map.width * status.map.resolution,
        status.map.origin[1] + status.map.height * status.map.resolution);
  } else {
    Object.values(status.tracks || {}).forEach(t => t.forEach(p => add(p[0], p[1])));
    (status.victims || []).forEach(v => add(v.x, v.y));
    (status.reports || []).forEach(r => add(r.x, r.y));
    if (!isFinite(x0)) { x0 = 0; y0 = 0; x1 = 10; y1 = 10; }
    const m = 2; x0 -= m; y0 -= m; x1 += m; y1 += m;
  }
  const s = Math.min(canvas.width / (x1 - x0), canvas.height / (y1 - y0));
  return { x0: x0, y0: y0, s: s, h: (y1 - y0) * s };
}
window.toCanvas = function (x, y) { return [(x - view.x0) * view.s, view.h - (y - view.y0) * view.s]; };

function draw(status) {
  view = fit(status);
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  if (mapImage && mapImage.naturalWidth) {
    const m = mapImage.info;
    const [px, py] = toCanvas(m.origin[0], m.origin[1] + m.height * m.resolution);
    ctx.drawImage(mapImage, px, py, m.width * m.resolution * view.s, m.height * m.resolution * view.s);
  }
  Object.keys(status.tracks || {}).sort().forEach((agent, i) => {
    const t = status.tracks[agent];
    ctx.strokeStyle = COLOURS[i % COLOURS.length];
    ctx.lineWidth = 2;
    ctx.beginPath();
    t.forEach((p, k) => { const [x, y] = toCanvas(p[0], p[1]); if (k) ctx.lineTo(x, y); else ctx.moveTo(x, y); });
    ctx.stroke();
  });
  ctx.fillStyle = "#26f";
  (status.tags || []).forEach(t => { const [x, y] = toCanvas(t.x, t.y); ctx.fillRect(x - 3, y - 3, 6, 6); });
  ctx.fillStyle = "#c60";
  (status.reports || []).forEach(r => {
    const [x, y] = toCanvas(r.x, r.y);
    ctx.beginPath(); ctx.arc(x, y, 4, 0, 2 * Math.PI); ctx.fill();
  });
  (status.victims || []).forEach(v => {
    const [x, y] = toCanvas(v.x, v.y);
    ctx.strokeStyle = v.state === 1 ? "#2a2" : v.state === 2 ? "#999" : "#d00";
    ctx.lineWidth = 4;
    ctx.beginPath(); ctx.moveTo(x - 8, y); ctx.lineTo(x + 8, y); ctx.moveTo(x, y - 8); ctx.lineTo(x, y + 8);
    ctx.stroke();
    ctx.fillStyle = "#000";
    ctx.font = "bold 13px sans-serif";
    ctx.fillText(String(v.id), x + 9, y - 9);
  });
}

// The lists are updated in place, keyed by id: an element the commander is pointing at (a Confirm button being
// clicked) stays the same element across updates, and crops already shown are not fetched again.
function keyed(id, tag, make) {
  let el = document.getElementById(id);
  if (!el) {
    el = document.createElement(tag);
    el.id = id;
    make(el);
  }
  return el;
}

// Puts `wanted` (in order) as the children of `parent`, moving only what is out of place.
function arrange(parent, wanted) {
  const keep = new Set(wanted);
  Array.from(parent.children).forEach(c => { if (!keep.has(c)) parent.removeChild(c); });
  wanted.forEach((el, i) => { if (parent.children[i] !== el) parent.insertBefore(el, parent.children[i] || null); });
}

function setText(el, text) { if (el.textContent !== text) el.textContent = text; }

function agentRow(a) {
  const tr = keyed("agent-" + a.name, "tr", tr => {
    for (let i = 0; i < 5; ++i) tr.appendChild(document.createElement("td"));
  });
  tr.className = a.link !== "up" ? "stale" : "";
  const text = [a.name, a.type, a.state, a.age === null ? "never" : Math.max(0, a.age).toFixed(1) + " s ago", a.link];
  text.forEach((t, i) => setText(tr.children[i], t));
  return tr;
}

function victimItem(v) {
  const li = keyed("victim-" + v.id, "li", li => {
    li.appendChild(document.createElement("div"));
    li.appendChild(document.createElement("span")).className = "crops";
    ["confirm", "discard"].forEach(action => {
      const b = document.createElement("button");
      b.textContent = action[0].toUpperCase() + action.slice(1);
      b.className = action;
      b.onclick = () => review(v.id, action);
      li.appendChild(b);
    });
  });
  li.className = "state-" + v.state;
  setText(li.children[0], "#" + v.id + " at (" + v.x.toFixed(1) + ", " + v.y.toFixed(1) + ") m, " + STATES[v.state] +
    ", found by " + v.agents.join(", ") + ", confidence " + v.confidence.toFixed(2) + ", " + v.detections +
    " detection(s)");
  const crops = li.children[1];
  const srcs = [];
  (v.crops || []).forEach((c, n) => ["color", "thermal"].forEach((kind, k) => {
    if (c[k]) srcs.push([kind + " crop " + n, "/api/v1/victims/" + v.id + "/" + n + "/" + kind + ".png"]);
  }));
  if (crops.dataset.srcs !== JSON.stringify(srcs)) {
    crops.dataset.srcs = JSON.stringify(srcs);
    crops.replaceChildren(...srcs.map(([alt, src]) => {
      const img = document.createElement("img");
      img.alt = alt;
      img.src = src;
      return img;
    }));
  }
  return li;
}

function lists(status) {
  arrange(document.querySelector("#team tbody"), (status.agents || []).map(agentRow));
  arrange(document.getElementById("victims"), (status.victims || []).map(victimItem));
  const ul = document.getElementById("reports");
  const text = (status.reports || []).map(r => r.agent + ": " + r.kind +
    (r.description ? " (" + r.description + ")" : "") + " at (" + r.x.toFixed(1) + ", " + r.y.toFixed(1) + ")");
  while (ul.children.length > text.length) ul.removeChild(ul.lastChild);
  text.forEach((t, i) => setText(ul.children[i] || ul.appendChild(document.createElement("li")), t));
}

async function review(id, action) {
  const msg = document.getElementById("review-message");
  const token = document.getElementById("token").value || sessionStorage.getItem("commanderToken") || "";
  sessionStorage.setItem("commanderToken", token);
  msg.textContent = "sending " + action + " of victim " + id + "…";
  try {
    const r = await fetch("/api/v1/victims/" + id + "/review", {
      method: "POST", headers: { "Content-Type": "application/json", "Authorization": "Bearer " + token },
      body: JSON.stringify({ action: action, note: "from the status page" }) });
    const body = await r.json();
    msg.textContent = r.ok ? body.message : "refused (" + r.status + "): " + (body.error || body.message);
  } catch (e) {
    msg.textContent = "not sent: " + e;
  }
}

function show(status) {
  window.rescueStatus = status;
  // A new grid is loaded beside the one shown, which stays until the new one is there (the station's grid changes
  // more often than a slow link loads it).
  if (status.map && status.map.version !== mapVersion && !loading) {
    mapVersion = status.map.version;
    const next = new Image();
    next.info = status.map;  // the grid's geometry as this image has it (the grid grows)
    loading = true;
    next.onload = () => { mapImage = next; loading = false; draw(window.rescueStatus); };
    next.onerror = () => { loading = false; mapVersion = null; };
    next.src = "/api/v1/map.png?v=" + mapVersion;
  }
  draw(status);
  lists(status);
  document.getElementById("updated").textContent = "updated " + new Date().toLocaleTimeString();
}

function connect() {
  const conn = document.getElementById("connection");
  const es = new EventSource("/api/v1/events");
  es.addEventListener("status", e => { conn.textContent = "live"; conn.className = "up"; show(JSON.parse(e.data)); });
  es.onerror = () => { conn.textContent = "reconnecting…"; conn.className = "down"; };
}

fetch("/api/v1/status").then(r => r.json()).then(show).catch(() => {});
connect();
