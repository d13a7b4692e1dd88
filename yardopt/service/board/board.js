// yardopt plan board: the live plan of a terminal's cranes.
//
// Plain JavaScript, nothing from the internet. Every text from the service goes into
// the page through textContent or setAttribute (ids may hold "<", quotes, "="), never
// through innerHTML. The service is read with fetch() and the Bearer token; the live
// updates come from /api/stream, read as a ReadableStream (EventSource cannot send the
// Authorization header) and parsed as text/event-stream.
"use strict";

(function () {
  const TOKEN_KEY = "yardopt-token";
  const WINDOW_KEY = "yardopt-window-h";
  const BEFORE_S = 15 * 60; // the charts begin 15 min before the plan's now
  const JOBS_NEXT = 8;
  const HEALTH_EVERY_MS = 5000;
  const JOBS_EVERY_MS = 20000;
  const STREAM_SILENCE_MS = 75000; // no byte (not even a heartbeat) for this long: reconnect
  const BACKOFF_FIRST_MS = 1000;
  const BACKOFF_MAX_MS = 30000;
  const SVG_NS = "http://www.w3.org/2000/svg";
  // calm, distinguishable colours for the cranes; no red (red is for late)
  const PALETTE = [
    "#3f72af", "#4f9a6b", "#9a6fb0", "#d08a3a", "#3c9aa8",
    "#8c6d4f", "#6f7fb8", "#a3a03c", "#5b8fd1", "#7a9a5a",
  ];

  const state = {
    token: null,
    generation: 0, // bumped when the token changes: loops of an older token stop
    plan: null,
    trajectories: null,
    kpis: null,
    jobs: {},
    jobErrors: {},
    windowH: 4,
    conn: "idle", // idle | connecting | connected | disconnected
    retryIn: 0,
    replanning: false,
    failure: null,
    clock: null, // {now, at (performance.now ms), rate (day s per ms)}
    offset: 0, // clock seconds of day minus plan seconds
    wraps: false, // clock times wrap at midnight (a day with a start date-time)
    refreshing: null,
    refreshAgain: false,
    streamAbort: null,
    timers: [],
  };

  // ---------------------------------------------------------------- helpers

  const $ = (id) => document.getElementById(id);

  function el(tag, attrs, text) {
    const node = document.createElement(tag);
    if (attrs) for (const [k, v] of Object.entries(attrs)) if (v !== null && v !== undefined) node.setAttribute(k, String(v));
    if (text !== undefined && text !== null) node.textContent = String(text);
    return node;
  }

  function svg(tag, attrs, parent, text) {
    const node = document.createElementNS(SVG_NS, tag);
    if (attrs) for (const [k, v] of Object.entries(attrs)) if (v !== null && v !== undefined) node.setAttribute(k, String(v));
    if (text !== undefined && text !== null) node.textContent = String(text);
    if (parent) parent.appendChild(node);
    return node;
  }

  function clear(node) {
    while (node.firstChild) node.removeChild(node.firstChild);
  }

  const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));

  function finite(v) {
    return typeof v === "number" && Number.isFinite(v);
  }

  const NUMBER = new Intl.NumberFormat("en", { maximumFractionDigits: 0 });
  const NUMBER1 = new Intl.NumberFormat("en", { maximumFractionDigits: 1 });

  function pad2(n) {
    return String(n).padStart(2, "0");
  }

  // a clock text as the service writes it: an ISO date-time ("2026-05-04T06:20:00+02:00",
  // a day with a start: {seconds of the day, wraps: true}) or HH:MM:SS from the day's 0
  // (hours run on past 24, "-" before 0: {seconds, wraps: false})
  function clockSecondsOf(text) {
    if (typeof text !== "string") return null;
    let m = /T(\d{2}):(\d{2})(?::(\d{2})(?:\.(\d+))?)?/.exec(text);
    let wraps = true;
    let sign = 1;
    if (!m) {
      m = /^\s*(-?)(\d+):(\d{2})(?::(\d{2})(?:\.(\d+))?)?\s*$/.exec(text);
      if (!m) return null;
      wraps = false;
      sign = m[1] === "-" ? -1 : 1;
      m = [m[0], m[2], m[3], m[4], m[5]];
    }
    const frac = m[4] ? Number("0." + m[4]) : 0;
    const seconds = Number(m[1]) * 3600 + Number(m[2]) * 60 + (m[3] ? Number(m[3]) : 0) + frac;
    return { seconds: sign * seconds, wraps };
  }

  // the plan's seconds shown as a clock time, on the plan's own clock
  function clockText(t, seconds) {
    if (!finite(t)) return "";
    let s = Math.round(t + state.offset);
    if (state.wraps) s = ((s % 86400) + 86400) % 86400;
    const sign = s < 0 ? "-" : "";
    s = Math.abs(s);
    const h = Math.floor(s / 3600);
    const m = Math.floor((s % 3600) / 60);
    const text = sign + pad2(h) + ":" + pad2(m);
    return seconds ? text + ":" + pad2(s % 60) : text;
  }

  // a clock text as sent, trimmed to HH:MM:SS (the date, fraction and offset dropped)
  function shortClock(text, t) {
    if (typeof text === "string") {
      const m = /(?:^|[T\s])(\d{1,2}:\d{2}(?::\d{2})?)/.exec(text);
      if (m) return m[1];
      if (text) return text;
    }
    return clockText(t, true);
  }

  function duration(s) {
    if (!finite(s)) return { value: "–", unit: "" };
    const a = Math.abs(s);
    const sign = s < 0 ? "−" : "";
    if (a < 90) return { value: sign + NUMBER.format(a), unit: "s" };
    if (a < 3600) {
      const m = a / 60;
      return { value: sign + (m < 10 ? NUMBER1.format(m) : NUMBER.format(m)), unit: "min" };
    }
    const h = a / 3600;
    return { value: sign + (h < 10 ? NUMBER1.format(h) : NUMBER.format(h)), unit: "h" };
  }

  function durationText(s) {
    const d = duration(s);
    return d.unit ? d.value + " " + d.unit : d.value;
  }

  function craneColour(crane) {
    const cranes = (state.plan && state.plan.cranes) || [];
    let i = cranes.indexOf(crane);
    if (i < 0) i = cranes.length + Math.abs(hash(crane));
    return PALETTE[i % PALETTE.length];
  }

  function hash(text) {
    let h = 0;
    for (let i = 0; i < text.length; i++) h = (h * 31 + text.charCodeAt(i)) | 0;
    return h;
  }

  function apiUrl(path) {
    return new URL(path, document.baseURI).toString();
  }

  // ---------------------------------------------------------------- the token

  class AuthError extends Error {}

  class HttpError extends Error {
    constructor(status, detail) {
      super(detail ? "HTTP " + status + ": " + detail : "HTTP " + status);
      this.status = status;
    }
  }

  // a token fit for an HTTP header: visible ASCII, no spaces
  function validToken(text) {
    return typeof text === "string" && /^[\x21-\x7e]{1,4096}$/.test(text);
  }

  function readStoredToken() {
    try {
      return localStorage.getItem(TOKEN_KEY);
    } catch (e) {
      return null;
    }
  }

  function storeToken(token) {
    try {
      if (token === null) localStorage.removeItem(TOKEN_KEY);
      else localStorage.setItem(TOKEN_KEY, token);
    } catch (e) {
      /* private mode: kept for this page only */
    }
  }

  // a token given once as /#token=...: stored, and the hash removed from the address
  function takeTokenFromHash() {
    const hash = location.hash || "";
    if (!hash.startsWith("#token=")) return null;
    let token = hash.slice("#token=".length);
    try {
      token = decodeURIComponent(token);
    } catch (e) {
      /* kept as written */
    }
    history.replaceState(null, "", location.pathname + location.search);
    token = token.trim();
    return validToken(token) ? token : null;
  }

  function askForToken(message) {
    state.generation++;
    stopLoops();
    state.token = null;
    storeToken(null);
    state.plan = null;
    document.body.dataset.version = "";
    clearBoard();
    $("board").hidden = true;
    $("logout").hidden = true;
    $("login").hidden = false;
    const msg = $("token-message");
    msg.hidden = !message;
    msg.textContent = message || "";
    setConn("idle");
    const input = $("token");
    input.value = "";
    input.focus();
  }

  function useToken(token) {
    state.generation++;
    stopLoops();
    state.token = token;
    storeToken(token);
    $("login").hidden = true;
    $("board").hidden = false;
    $("logout").hidden = false;
    startLoops();
  }

  // ---------------------------------------------------------------- the API

  async function api(path) {
    const generation = state.generation;
    const response = await fetch(apiUrl(path), {
      headers: { Authorization: "Bearer " + state.token, Accept: "application/json" },
      cache: "no-store",
    });
    if (generation !== state.generation) throw new AuthError("the token changed");
    if (response.status === 401 || response.status === 403) {
      const detail = await errorDetail(response);
      authRefused(response.status, detail);
      throw new AuthError(detail);
    }
    if (!response.ok) throw new HttpError(response.status, await errorDetail(response));
    return response.json();
  }

  async function errorDetail(response) {
    try {
      const body = await response.json();
      if (body && typeof body.detail === "string") return body.detail;
    } catch (e) {
      /* not JSON */
    }
    return response.statusText || "";
  }

  function authRefused(status, detail) {
    if (status === 401) askForToken("The token was refused" + (detail ? " (" + detail + ")" : "") + ". Please enter it again.");
    else askForToken("This token may not read the plan" + (detail ? " (" + detail + ")" : "") + ": the board needs a planner's or a viewer's token.");
  }

  // ---------------------------------------------------------------- loading

  function windowOf(plan) {
    const now = finite(plan.now) ? plan.now : 0;
    return { since: now - BEFORE_S, until: now + state.windowH * 3600, now };
  }

  // fetches the plan, its trajectories, the KPIs and each crane's next jobs, then redraws;
  // calls while one runs are folded into one more run after it
  function refresh() {
    if (state.refreshing) {
      state.refreshAgain = true;
      return state.refreshing;
    }
    state.refreshing = (async () => {
      try {
        do {
          state.refreshAgain = false;
          await loadAll();
        } while (state.refreshAgain && state.token);
      } finally {
        state.refreshing = null;
      }
    })();
    return state.refreshing;
  }

  async function loadAll() {
    if (!state.token) return;
    const generation = state.generation;
    let plan;
    try {
      plan = await api("api/plan");
    } catch (e) {
      if (e instanceof AuthError) return;
      if (e instanceof HttpError && (e.status === 404 || e.status === 503)) showNote("waiting for the first plan");
      else showNote("could not load the plan: " + e.message);
      return;
    }
    const win = windowOf(plan);
    const cranes = Array.isArray(plan.cranes) ? plan.cranes.map(String) : [];
    const q = "?since=" + encodeURIComponent(win.since) + "&until=" + encodeURIComponent(win.until);
    const [trajectories, kpis, jobs] = await Promise.all([
      api("api/plan/trajectories" + q).catch((e) => e),
      api("api/kpis").catch((e) => e),
      Promise.all(cranes.map((c) => api("api/cranes/" + encodeURIComponent(c) + "/work-orders?next=" + JOBS_NEXT).catch((e) => e))),
    ]);
    if (generation !== state.generation) return;
    if ([trajectories, kpis, ...jobs].some((r) => r instanceof AuthError)) return;
    state.plan = plan;
    state.trajectories = trajectories instanceof Error ? null : trajectories;
    state.kpis = kpis instanceof Error ? null : kpis;
    state.jobs = {};
    state.jobErrors = {};
    cranes.forEach((c, i) => {
      if (jobs[i] instanceof Error) state.jobErrors[c] = jobs[i].message;
      else state.jobs[c] = jobs[i];
    });
    const problems = [];
    if (trajectories instanceof Error) problems.push("trajectories: " + trajectories.message);
    if (kpis instanceof Error) problems.push("KPIs: " + kpis.message);
    showNote(problems.length ? "could not load " + problems.join("; ") : null);
    draw();
  }

  async function refreshJobs() {
    const plan = state.plan;
    if (!plan || !state.token || state.refreshing) return;
    const generation = state.generation;
    const cranes = (plan.cranes || []).map(String);
    const jobs = await Promise.all(cranes.map((c) => api("api/cranes/" + encodeURIComponent(c) + "/work-orders?next=" + JOBS_NEXT).catch((e) => e)));
    if (generation !== state.generation || state.plan !== plan) return;
    if (jobs.some((r) => r instanceof AuthError)) return;
    cranes.forEach((c, i) => {
      if (jobs[i] instanceof Error) state.jobErrors[c] = jobs[i].message;
      else {
        state.jobs[c] = jobs[i];
        delete state.jobErrors[c];
      }
    });
    drawJobs();
  }

  async function pollHealth() {
    if (!state.token) return;
    let health;
    try {
      health = await api("api/health");
    } catch (e) {
      return; // the stream's state says whether the service is reachable
    }
    const at = performance.now();
    if (finite(health.now)) {
      const last = state.clock;
      let rate = last ? last.rate : null;
      if (last && at - last.at > 500) {
        const measured = (health.now - last.now) / (at - last.at);
        if (measured >= 0 && Number.isFinite(measured)) rate = measured;
      }
      state.clock = { now: health.now, at, rate, text: health.now_clock };
    }
    state.replanning = !!health.replanning;
    if (typeof health.last_failure === "string" && health.last_failure) {
      if (!state.failure || state.failure.message !== health.last_failure) state.failure = { message: health.last_failure };
    }
    updateStatus();
    updateClock();
    const shown = state.plan ? state.plan.version : null;
    if (finite(health.version) && health.version !== shown && state.conn !== "connected") refresh();
  }

  // ---------------------------------------------------------------- the stream

  // reads /api/stream until it ends, calling onEvent(type, data) per event
  async function readEventStream(body, onEvent, onBytes) {
    const reader = body.getReader();
    const decoder = new TextDecoder("utf-8");
    let buffer = "";
    let first = true;
    let type = "";
    let data = [];
    const line = (text) => {
      if (text === "") {
        if (data.length) onEvent(type || "message", data.join("\n"));
        type = "";
        data = [];
        return;
      }
      if (text.charCodeAt(0) === 58) return; // ':' a comment: the heartbeat
      const colon = text.indexOf(":");
      const field = colon < 0 ? text : text.slice(0, colon);
      let value = colon < 0 ? "" : text.slice(colon + 1);
      if (value.charCodeAt(0) === 32) value = value.slice(1);
      if (field === "event") type = value;
      else if (field === "data") data.push(value);
      else if (field === "retry" && /^\d+$/.test(value)) state.retryFirst = Math.max(250, Number(value));
      // "id" and unknown fields: ignored
    };
    for (;;) {
      const { value, done } = await reader.read();
      if (done) break;
      onBytes();
      buffer += decoder.decode(value, { stream: true });
      if (first && buffer.length) {
        if (buffer.charCodeAt(0) === 0xfeff) buffer = buffer.slice(1);
        first = false;
      }
      let start = 0;
      for (;;) {
        let i = start;
        while (i < buffer.length && buffer[i] !== "\n" && buffer[i] !== "\r") i++;
        if (i >= buffer.length) break;
        if (buffer[i] === "\r" && i === buffer.length - 1) break; // "\r\n" split over chunks
        line(buffer.slice(start, i));
        start = i + (buffer[i] === "\r" && buffer[i + 1] === "\n" ? 2 : 1);
      }
      buffer = buffer.slice(start);
    }
  }

  function onStreamEvent(type, text) {
    let data = null;
    try {
      data = JSON.parse(text);
    } catch (e) {
      data = null;
    }
    if (type === "plan") {
      state.replanning = false;
      updateStatus();
      const shown = state.plan ? state.plan.version : null;
      if (!data || data.version !== shown) refresh();
    } else if (type === "failure") {
      const message = data && typeof data.message === "string" ? data.message : text;
      state.failure = { message };
      state.replanning = false;
      updateStatus();
    } else if (type === "replanning") {
      state.replanning = true;
      updateStatus();
    }
  }

  async function streamLoop(generation) {
    let backoff = null;
    while (generation === state.generation && state.token) {
      const abort = new AbortController();
      state.streamAbort = abort;
      let silence = null;
      const awake = () => {
        clearTimeout(silence);
        silence = setTimeout(() => abort.abort(), STREAM_SILENCE_MS);
      };
      try {
        setConn("connecting");
        const response = await fetch(apiUrl("api/stream"), {
          headers: { Authorization: "Bearer " + state.token, Accept: "text/event-stream" },
          cache: "no-store",
          signal: abort.signal,
        });
        if (generation !== state.generation) return;
        if (response.status === 401 || response.status === 403) {
          authRefused(response.status, await errorDetail(response));
          return;
        }
        if (!response.ok || !response.body) throw new HttpError(response.status, await errorDetail(response));
        setConn("connected");
        backoff = null;
        awake();
        await readEventStream(response.body, onStreamEvent, awake);
      } catch (e) {
        /* dropped: reconnect below */
      } finally {
        clearTimeout(silence);
        if (state.streamAbort === abort) state.streamAbort = null;
      }
      if (generation !== state.generation) return;
      backoff = backoff === null ? state.retryFirst || BACKOFF_FIRST_MS : Math.min(backoff * 2, BACKOFF_MAX_MS);
      const wait = backoff * (0.8 + 0.4 * Math.random());
      state.retryIn = Math.round(wait / 1000);
      setConn("disconnected");
      await sleep(wait);
    }
  }

  function startLoops() {
    const generation = state.generation;
    refresh();
    streamLoop(generation);
    pollHealth();
    setTimeout(() => { if (generation === state.generation) pollHealth(); }, 1200); // the clock's rate
    state.timers.push(setInterval(pollHealth, HEALTH_EVERY_MS));
    state.timers.push(setInterval(refreshJobs, JOBS_EVERY_MS));
    state.timers.push(setInterval(updateClock, 1000));
  }

  function stopLoops() {
    for (const t of state.timers) clearInterval(t);
    state.timers = [];
    if (state.streamAbort) state.streamAbort.abort();
    state.streamAbort = null;
    state.clock = null;
    state.failure = null;
    state.replanning = false;
  }

  // ---------------------------------------------------------------- the header

  function setConn(conn) {
    state.conn = conn;
    updateStatus();
  }

  function updateStatus() {
    const status = $("status");
    const text = status.querySelector(".text");
    clear(text);
    let word;
    if (state.conn === "connected") word = "connected";
    else if (state.conn === "connecting") word = "connecting…";
    else if (state.conn === "disconnected") word = "disconnected, retrying in " + state.retryIn + " s";
    else word = "not connected";
    if (state.replanning && state.conn === "connected") word = "connected · re-planning…";
    text.appendChild(document.createTextNode(word));
    if (state.note) {
      text.appendChild(document.createTextNode(" · " + state.note));
    }
    if (state.failure) {
      text.appendChild(document.createTextNode(" · "));
      text.appendChild(el("span", { class: "failure" }, "last failure: " + state.failure.message));
    }
    status.className = "status " + (state.replanning && state.conn === "connected" ? "replanning" : state.conn);
  }

  function showNote(note) {
    state.note = note || null;
    updateStatus();
  }

  function liveNow() {
    const c = state.clock;
    if (!c) return null;
    if (!finite(c.rate)) return c.now;
    return c.now + (performance.now() - c.at) * c.rate;
  }

  // the service's clock in the header and as a dashed line on the charts
  function updateClock() {
    const now = liveNow();
    $("clock").textContent = now === null ? "" : clockText(now, true);
    for (const id of ["gantt", "timespace"]) {
      const chart = $(id);
      const line = chart.querySelector("line.clock-line");
      const scale = chart.scaleOf;
      if (!line || !scale) continue;
      if (now === null || now < scale.since || now > scale.until || !state.plan || Math.abs(now - state.plan.now) < 1) {
        line.setAttribute("visibility", "hidden");
      } else {
        const x = scale.x(now);
        line.setAttribute("x1", x);
        line.setAttribute("x2", x);
        line.setAttribute("visibility", "visible");
      }
    }
  }

  // ---------------------------------------------------------------- drawing

  function clearBoard() {
    for (const id of ["kpis", "late-trains", "gantt", "timespace", "jobs", "legend-gantt", "legend-timespace"]) clear($(id));
    $("version").textContent = "";
    $("now").textContent = "";
    $("clock").textContent = "";
    $("plan-meta").textContent = "";
    $("gantt").scaleOf = null;
    $("timespace").scaleOf = null;
  }

  function draw() {
    const plan = state.plan;
    if (!plan) return;
    const clock = clockSecondsOf(plan.now_clock);
    state.offset = clock === null || !finite(plan.now) ? 0 : clock.seconds - plan.now;
    state.wraps = clock === null ? false : clock.wraps;
    $("version").textContent = String(plan.version);
    $("now").textContent = shortClock(plan.now_clock, plan.now);
    const meta = [];
    if (plan.solver) meta.push("solver " + plan.solver);
    if (plan.made_at) meta.push("made " + String(plan.made_at).replace("T", " ").replace(/\.\d+/, ""));
    if (plan.message) meta.push(String(plan.message));
    $("plan-meta").textContent = meta.join(" · ");
    drawKpis();
    drawLateTrains();
    drawGantt();
    drawTimeSpace();
    drawLegends();
    drawJobs();
    updateClock();
    document.body.dataset.version = String(plan.version);
  }

  function kpiSource() {
    if (state.kpis && state.kpis.kpis) return { kpis: state.kpis.kpis, late: state.kpis.late_trains };
    return { kpis: state.plan.kpis || {}, late: state.plan.late_trains };
  }

  function drawKpis() {
    const box = $("kpis");
    clear(box);
    const k = kpiSource().kpis;
    const count = (v) => ({ value: finite(v) ? NUMBER.format(v) : "–", unit: "" });
    const items = [
      ["lateness", "train lateness", duration(k.lateness), k.lateness > 0],
      ["late_trains", "late trains", count(k.late_trains), k.late_trains > 0],
      ["truck_wait_mean", "truck waiting, mean", duration(k.truck_wait_mean), false],
      ["truck_wait_max", "truck waiting, max", duration(k.truck_wait_max), false],
      ["empty_travel", "empty travel", duration(k.empty_travel), false],
      ["reassigned_moves", "reassigned moves", count(k.reassigned_moves), false],
    ];
    for (const [name, label, shown, late] of items) {
      const card = el("div", { class: "kpi" + (late ? " late" : ""), "data-kpi": name });
      card.appendChild(el("div", { class: "label" }, label));
      const value = el("div", { class: "value" }, shown.value);
      if (shown.unit) value.appendChild(el("span", { class: "unit" }, shown.unit));
      card.appendChild(value);
      box.appendChild(card);
    }
  }

  function drawLateTrains() {
    const box = $("late-trains");
    clear(box);
    const late = (kpiSource().late || []).filter((t) => t && !(t.late_s <= 0));
    if (!late.length) {
      box.appendChild(el("p", { class: "none" }, "no train late"));
      return;
    }
    const table = el("table", { class: "late-trains" });
    const head = el("tr");
    for (const [h, cls] of [["train"], ["due"], ["finish"], ["late", "num"]]) head.appendChild(el("th", { class: cls }, h));
    table.appendChild(el("thead")).appendChild(head);
    const body = table.appendChild(el("tbody"));
    for (const t of late) {
      const tr = el("tr", { class: "late", "data-train": t.train });
      tr.appendChild(el("td", { class: "late" }, t.train));
      tr.appendChild(el("td", null, shortClock(t.due_clock, t.due)));
      tr.appendChild(el("td", null, shortClock(t.finish_clock, t.finish)));
      tr.appendChild(el("td", { class: "num late" }, "+" + durationText(t.late_s)));
      body.appendChild(tr);
    }
    box.appendChild(table);
  }

  function chartWidth(node) {
    const w = node.parentNode.clientWidth;
    return Math.max(480, w || 1000);
  }

  // clock-time ticks: a round step that leaves about 90 px between labels
  function timeTicks(since, until, width) {
    const steps = [300, 600, 900, 1800, 3600, 7200, 10800, 21600];
    const span = until - since;
    let step = steps[steps.length - 1];
    for (const s of steps) {
      if ((span / s) * 90 <= width) {
        step = s;
        break;
      }
    }
    const ticks = [];
    const first = Math.ceil((since + state.offset) / step) * step - state.offset;
    for (let t = first; t <= until + 1e-6; t += step) ticks.push(t);
    return { ticks, step };
  }

  function timeScale(node, left, right) {
    const plan = state.plan;
    const win = windowOf(plan);
    const width = chartWidth(node);
    const inner = width - left - right;
    const x = (t) => left + ((t - win.since) / (win.until - win.since)) * inner;
    return { ...win, width, left, right, inner, x };
  }

  function drawTimeAxis(group, scale, top, bottom, labelsAt) {
    const { ticks, step } = timeTicks(scale.since, scale.until, scale.inner);
    const axis = svg("g", { class: "axis" }, group);
    for (const t of ticks) {
      const x = scale.x(t);
      const hour = Math.round(t + state.offset) % 3600 === 0;
      svg("line", { class: "gridline" + (hour ? " hour" : ""), x1: x, x2: x, y1: top, y2: bottom }, axis);
      svg("text", { x, y: labelsAt, "text-anchor": "middle" }, axis, clockText(t, step < 60));
    }
  }

  function drawNow(group, scale, top, bottom, label) {
    const x = scale.x(scale.now);
    svg("rect", { class: "past", x: scale.left, y: top, width: Math.max(0, x - scale.left), height: bottom - top }, group);
    svg("line", { class: "clock-line", x1: x, x2: x, y1: top, y2: bottom, visibility: "hidden" }, group);
    return () => {
      svg("line", { class: "now-line", x1: x, x2: x, y1: top - 4, y2: bottom }, group);
      if (label) svg("text", { class: "now-label", x: x + 4, y: top - 6 }, group, "now " + clockText(scale.now));
    };
  }

  function cranesOf(plan) {
    const cranes = Array.isArray(plan.cranes) ? plan.cranes.map(String) : [];
    for (const m of plan.moves || []) if (!cranes.includes(String(m.crane))) cranes.push(String(m.crane));
    return cranes;
  }

  function moveTitle(m) {
    const lines = [
      "move " + m.move + " · container " + m.container,
      "from " + m.from,
      "to " + m.to,
      "pick " + shortClock(m.pick_clock, m.pick) + " · end " + shortClock(m.end_clock, m.end),
      "crane " + m.crane + (finite(m.seq) ? " #" + m.seq : "") + " · " + String(m.status || "planned").replace(/_/g, " "),
    ];
    const extra = [];
    if (m.truck) extra.push("truck " + m.truck);
    if (m.train) extra.push("train " + m.train);
    if (finite(m.due)) extra.push("due " + clockText(m.due, true));
    if (extra.length) lines.push(extra.join(" · "));
    if (m.late_s > 0) lines.push("LATE by " + durationText(m.late_s));
    return lines.join("\n");
  }

  function drawGantt() {
    const node = $("gantt");
    clear(node);
    const plan = state.plan;
    const cranes = cranesOf(plan);
    const top = 34;
    const rowH = 34;
    const scale = timeScale(node, 92, 14);
    const height = top + rowH * Math.max(1, cranes.length) + 6;
    node.setAttribute("viewBox", "0 0 " + scale.width + " " + height);
    node.setAttribute("width", scale.width);
    node.setAttribute("height", height);
    node.scaleOf = scale;
    const bottom = top + rowH * Math.max(1, cranes.length);
    const back = svg("g", null, node);
    cranes.forEach((crane, i) => {
      const y = top + i * rowH;
      svg("rect", { class: "lane" + (i % 2 ? " odd" : ""), x: scale.left, y, width: scale.inner, height: rowH }, back);
      const short = crane.length > 9 ? crane.slice(0, 8) + "…" : crane;
      const label = svg("text", { class: "crane-label", x: 26, y: y + rowH / 2 + 4 }, back, short);
      label.setAttribute("data-crane", crane);
      svg("title", null, label, "crane " + crane);
      svg("rect", { x: 10, y: y + rowH / 2 - 5, width: 10, height: 10, rx: 2, fill: craneColour(crane) }, back);
    });
    drawTimeAxis(back, scale, top, bottom, top - 18);
    const nowTop = drawNow(back, scale, top, bottom, true);
    const bars = svg("g", { class: "bars" }, node);
    const row = new Map(cranes.map((c, i) => [c, i]));
    for (const m of plan.moves || []) {
      if (!finite(m.pick) || !finite(m.end) || m.end < scale.since || m.pick > scale.until) continue;
      const i = row.get(String(m.crane));
      const x0 = scale.x(Math.max(m.pick, scale.since));
      const x1 = scale.x(Math.min(m.end, scale.until));
      const w = Math.max(1.5, x1 - x0);
      const y = top + i * rowH + 6;
      // "done_by_plan": picked and ended by now by the plan, not reported done: greyed too
      const status = m.status === "done_by_plan" ? "done by-plan" : ["done", "under_way", "planned"].includes(m.status) ? m.status : "planned";
      const late = m.late_s > 0;
      const rect = svg("rect", {
        class: "move " + status + (late ? " late" : ""),
        x: x0, y, width: w, height: rowH - 12, rx: 2,
        fill: craneColour(String(m.crane)),
      }, bars);
      rect.setAttribute("data-move", String(m.move));
      rect.setAttribute("data-crane", String(m.crane));
      svg("title", null, rect, moveTitle(m));
      const label = String(m.move);
      if (w > label.length * 6.2 + 8) {
        svg("text", { class: "bar-label" + (status.startsWith("done") ? " on-done" : ""), x: x0 + 4, y: y + (rowH - 12) / 2 + 3.5 }, bars, label);
      }
    }
    nowTop();
    svg("rect", { class: "frame", x: scale.left, y: top, width: scale.inner, height: bottom - top }, node);
  }

  function niceStep(span, count) {
    const raw = span / Math.max(1, count);
    const p = Math.pow(10, Math.floor(Math.log10(raw)));
    for (const m of [1, 2, 2.5, 5, 10]) if (m * p >= raw) return m * p;
    return 10 * p;
  }

  function drawTimeSpace() {
    const node = $("timespace");
    clear(node);
    const plan = state.plan;
    const cranes = cranesOf(plan);
    const paths = (state.trajectories && state.trajectories.cranes) || {};
    const top = 24;
    const plotH = 300;
    const bottom = top + plotH;
    const height = bottom + 28;
    const scale = timeScale(node, 92, 14);
    node.setAttribute("viewBox", "0 0 " + scale.width + " " + height);
    node.setAttribute("width", scale.width);
    node.setAttribute("height", height);
    node.scaleOf = scale;
    let lo = Infinity;
    let hi = -Infinity;
    for (const c of cranes) {
      const p = paths[c];
      if (!p || !Array.isArray(p.x)) continue;
      for (const v of p.x) if (finite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
    }
    if (!Number.isFinite(lo)) { lo = 0; hi = 100; }
    if (lo >= 0 && lo < (hi - lo) * 0.5) lo = 0;
    if (hi - lo < 10) { hi += 5; lo = Math.max(0, lo - 5); }
    const step = niceStep(hi - lo, 6);
    lo = Math.floor(lo / step) * step;
    hi = Math.ceil(hi / step) * step;
    const y = (v) => bottom - ((v - lo) / (hi - lo)) * plotH;
    const back = svg("g", null, node);
    svg("rect", { class: "lane", x: scale.left, y: top, width: scale.inner, height: plotH }, back);
    const axis = svg("g", { class: "axis" }, back);
    for (let v = lo; v <= hi + 1e-9; v += step) {
      svg("line", { class: "gridline", x1: scale.left, x2: scale.left + scale.inner, y1: y(v), y2: y(v) }, axis);
      svg("text", { x: scale.left - 8, y: y(v) + 4, "text-anchor": "end" }, axis, NUMBER1.format(v));
    }
    svg("text", { class: "axis-title", x: 14, y: top + plotH / 2, transform: "rotate(-90 14 " + (top + plotH / 2) + ")", "text-anchor": "middle" }, back, "gantry x (m)");
    drawTimeAxis(back, scale, top, bottom, bottom + 16);
    const nowTop = drawNow(back, scale, top, bottom, true);
    const lines = svg("g", { class: "paths" }, node);
    for (const c of cranes) {
      const p = paths[c] || { t: [], x: [] };
      const ts = Array.isArray(p.t) ? p.t : [];
      const xs = Array.isArray(p.x) ? p.x : [];
      const points = [];
      const n = Math.min(ts.length, xs.length);
      for (let i = 0; i < n; i++) {
        if (!finite(ts[i]) || !finite(xs[i])) continue;
        const t = Math.min(Math.max(ts[i], scale.since), scale.until);
        points.push(scale.x(t).toFixed(1) + "," + y(xs[i]).toFixed(1));
      }
      const line = svg("polyline", { class: "path", points: points.join(" "), stroke: craneColour(c) }, lines);
      line.setAttribute("data-crane", c);
      svg("title", null, line, "crane " + c);
    }
    nowTop();
    svg("rect", { class: "frame", x: scale.left, y: top, width: scale.inner, height: plotH }, node);
  }

  function legendItem(list, swatchClass, label, colour) {
    const li = el("li");
    const swatch = el("span", { class: "swatch " + swatchClass });
    if (colour) swatch.style.background = colour;
    li.appendChild(swatch);
    li.appendChild(document.createTextNode(label));
    list.appendChild(li);
  }

  function drawLegends() {
    const cranes = cranesOf(state.plan);
    const g = $("legend-gantt");
    clear(g);
    for (const c of cranes) legendItem(g, "", c, craneColour(c));
    legendItem(g, "outlined", "under way");
    legendItem(g, "done", "done");
    legendItem(g, "late", "late");
    legendItem(g, "now", "plan's now");
    legendItem(g, "clock", "clock");
    const t = $("legend-timespace");
    clear(t);
    for (const c of cranes) legendItem(t, "line", c, craneColour(c));
    legendItem(t, "now", "plan's now");
  }

  function drawJobs() {
    const box = $("jobs");
    clear(box);
    if (!state.plan) return;
    for (const crane of cranesOf(state.plan)) {
      const card = el("div", { class: "crane-jobs" });
      const h = el("h3");
      const swatch = el("span", { class: "swatch" });
      swatch.style.background = craneColour(crane);
      h.appendChild(swatch);
      h.appendChild(document.createTextNode(crane));
      const orders = state.jobs[crane];
      h.appendChild(el("span", { class: "sub" }, "next " + JOBS_NEXT + " jobs"));
      card.appendChild(h);
      const table = el("table", { class: "jobs" });
      table.setAttribute("data-crane", crane);
      const head = el("tr");
      for (const [name, cls] of [["#", "num"], ["move"], ["container"], ["from → to"], ["start"], ["truck"], ["late", "num"]]) {
        head.appendChild(el("th", { class: cls }, name));
      }
      table.appendChild(el("thead")).appendChild(head);
      const body = table.appendChild(el("tbody"));
      const rows = orders && Array.isArray(orders.work_orders) ? orders.work_orders : [];
      for (const o of rows) {
        const late = o.late_s > 0;
        const tr = el("tr", late ? { class: "late" } : null);
        tr.setAttribute("data-move", String(o.move));
        tr.appendChild(el("td", { class: "num" }, o["#"]));
        tr.appendChild(el("td", null, o.move));
        tr.appendChild(el("td", null, o.container));
        const route = el("td", { class: "route" });
        route.appendChild(el("div", { class: "from" }, o.from));
        const to = el("div", { class: "to" });
        to.appendChild(el("span", { class: "arrow" }, "→"));
        to.appendChild(document.createTextNode(String(o.to)));
        route.appendChild(to);
        tr.appendChild(route);
        tr.appendChild(el("td", null, shortClock(o.start_clock, o.start)));
        tr.appendChild(el("td", null, o.truck || ""));
        tr.appendChild(el("td", { class: "num" + (late ? " late" : "") }, late ? "+" + durationText(o.late_s) : "–"));
        body.appendChild(tr);
      }
      if (!rows.length) {
        const tr = el("tr");
        const text = state.jobErrors[crane] ? "could not load: " + state.jobErrors[crane] : "no open jobs";
        tr.appendChild(el("td", { class: "empty", colspan: 7 }, text));
        body.appendChild(tr);
      }
      card.appendChild(table);
      box.appendChild(card);
    }
  }

  // ---------------------------------------------------------------- start

  function start() {
    const stored = Number(readStoredWindow());
    if ([2, 4, 8].includes(stored)) state.windowH = stored;
    const select = $("window");
    select.value = String(state.windowH);
    select.addEventListener("change", () => {
      const h = Number(select.value);
      if (![2, 4, 8].includes(h)) return;
      state.windowH = h;
      try {
        localStorage.setItem(WINDOW_KEY, String(h));
      } catch (e) {
        /* not kept */
      }
      if (state.plan) draw();
      refresh(); // the trajectories of the wider window
    });
    $("token-form").addEventListener("submit", (event) => {
      event.preventDefault();
      const token = $("token").value.trim();
      if (!validToken(token)) {
        const msg = $("token-message");
        msg.hidden = false;
        msg.textContent = "A token is one word of letters, digits and signs, without spaces.";
        return;
      }
      useToken(token);
    });
    $("logout").addEventListener("click", () => askForToken(null));
    let resizing = null;
    window.addEventListener("resize", () => {
      clearTimeout(resizing);
      resizing = setTimeout(() => { if (state.plan) draw(); }, 150);
    });
    window.addEventListener("hashchange", () => {
      const token = takeTokenFromHash();
      if (token) useToken(token);
    });
    window.addEventListener("storage", (event) => {
      if (event.key !== TOKEN_KEY) return;
      if (event.newValue && event.newValue !== state.token && validToken(event.newValue)) useToken(event.newValue);
      else if (!event.newValue && state.token) askForToken(null);
    });
    const token = takeTokenFromHash() || readStoredToken();
    if (token && validToken(token)) useToken(token);
    else askForToken(null);
  }

  function readStoredWindow() {
    try {
      return localStorage.getItem(WINDOW_KEY);
    } catch (e) {
      return null;
    }
  }

  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", start);
  else start();
})();
