// The mission page: draws each section the server pushes (server-sent events). Text from ROS goes
// into the page only as textContent or as a numeric attribute, never as markup.
"use strict";

const SVG = "http://www.w3.org/2000/svg";
const STATES = ["planned", "running", "succeeded", "failed", "cancelled"];
const NODE_STATES = ["start", "done", "running", "failed", "waiting"];
const MIN_PX_PER_S = 25, ROW = 22, LANE_LABEL = 90, NODE_W = 170, NODE_H = 40;
const sections = {};

function safe(value, allowed, fallback) {
  return allowed.includes(value) ? value : fallback;
}

function el(tag, className, text) {
  const node = document.createElement(tag);
  if (className) node.className = className;
  if (text !== undefined && text !== null) node.textContent = String(text);
  return node;
}

function svg(tag, attributes, text) {
  const node = document.createElementNS(SVG, tag);
  for (const [name, value] of Object.entries(attributes)) node.setAttribute(name, value);
  if (text !== undefined) node.textContent = String(text);
  return node;
}

function number(value) {
  const n = Number(value);
  return Number.isFinite(n) ? n : 0;
}

function clear(node) {
  while (node.firstChild) node.removeChild(node.firstChild);
}

function row(cells) {
  const tr = el("tr");
  for (const cell of cells) tr.appendChild(el("td", "", cell));
  return tr;
}

function label(action) {
  return `${action.name}(${(action.arguments || []).join(",")})`;
}

function drawPlan(plan) {
  const gantt = document.getElementById("gantt");
  clear(gantt);
  const clock = number(plan.clock);
  const current = plan.actions.filter((a) => a.plan === plan.current_plan);
  const started = current.filter((a) => a.started !== null).map((a) => number(a.started) - number(a.planned_start));
  const planOrigin = started.length ? Math.min(...started) : clock;
  const bars = plan.actions.map((a) => {
    let start = a.started !== null ? number(a.started) : planOrigin + number(a.planned_start);
    let end = a.ended !== null ? number(a.ended) : a.state === "running" ? Math.max(clock, start) : start + number(a.duration);
    return { action: a, start, end: Math.max(end, start + 0.3) };
  });
  // the chart starts with the first action or replan, not with the dashboard
  const t0 = Math.min(clock, ...bars.map((b) => b.start), ...plan.replans.map((r) => number(r.time)));
  const lanes = {};
  for (const bar of bars) {
    const lane = bar.action.robot || "plan";
    const rows = (lanes[lane] = lanes[lane] || []);
    let index = rows.findIndex((rowEnd) => rowEnd <= bar.start);
    if (index < 0) { index = rows.length; rows.push(0); }
    rows[index] = bar.end;
    bar.lane = lane;
    bar.row = index;
  }
  let y = 18;
  const laneTop = {};
  for (const lane of Object.keys(lanes).sort()) {
    laneTop[lane] = y;
    gantt.appendChild(svg("text", { x: 4, y: y + 15, class: "lane" }, lane));
    y += lanes[lane].length * ROW + 8;
    gantt.appendChild(svg("line", { x1: 0, x2: 4000, y1: y - 4, y2: y - 4, class: "axis" }));
  }
  const span = Math.max(clock, ...bars.map((b) => b.end), t0 + 1) - t0;
  const PX_PER_S = Math.max(MIN_PX_PER_S, (gantt.parentNode.clientWidth - LANE_LABEL - 40) / span);
  const xOf = (t) => LANE_LABEL + (t - t0) * PX_PER_S;
  let right = xOf(clock);
  for (const bar of bars) {
    const a = bar.action;
    const x = xOf(bar.start), w = (bar.end - bar.start) * PX_PER_S;
    const top = laneTop[bar.lane] + bar.row * ROW;
    right = Math.max(right, x + w);
    const state = safe(a.state, STATES, "planned");
    const g = svg("g", { class: "bar", "data-key": `${number(a.plan)}.${number(a.action_id)}`, "data-state": state });
    g.appendChild(svg("title", {}, `${label(a)} ${state}${a.reason ? ": " + a.reason : ""}`));
    g.appendChild(svg("rect", { x, y: top, width: w, height: ROW - 4, class: `bar ${state}` }));
    const text = svg("text", { x: x + 3, y: top + 13, class: state === "failed" || state === "succeeded" ? "on-dark" : "" }, label(a));
    g.appendChild(text);
    gantt.appendChild(g);
  }
  for (const replan of plan.replans) {
    const x = xOf(number(replan.time));
    const g = svg("g", { class: "replan-mark" });
    g.appendChild(svg("title", {}, `attempt ${number(replan.attempt)}: ${replan.reason}`));
    g.appendChild(svg("line", { x1: x, x2: x, y1: 0, y2: y, class: "replan" }));
    g.appendChild(svg("text", { x: x + 2, y: 11 }, `replan ${number(replan.attempt)}`));
    gantt.appendChild(g);
  }
  gantt.setAttribute("width", Math.max(600, right + 300));
  gantt.setAttribute("height", y + 4);
  const list = document.getElementById("replans");
  clear(list);
  for (const replan of plan.replans) {
    list.appendChild(el("li", "replan", `t=${number(replan.time).toFixed(1)} s, attempt ${number(replan.attempt)}: ${replan.reason}`));
  }
}

function drawGraph(graph) {
  const area = document.getElementById("graph");
  clear(area);
  const place = {};
  let width = 200, height = 60;
  for (const node of graph.nodes) {
    place[node.id] = { x: number(node.x) + 10, y: number(node.y) + 10 };
    width = Math.max(width, number(node.x) + NODE_W + 30);
    height = Math.max(height, number(node.y) + NODE_H + 30);
  }
  for (const edge of graph.edges) {
    const a = place[edge.source], b = place[edge.sink];
    if (!a || !b) continue;
    const g = svg("g", {});
    g.appendChild(svg("title", {}, edge.label));
    g.appendChild(svg("line", { x1: a.x + NODE_W, y1: a.y + NODE_H / 2, x2: b.x, y2: b.y + NODE_H / 2, class: edge.active ? "edge active" : "edge" }));
    area.appendChild(g);
  }
  for (const node of graph.nodes) {
    const p = place[node.id];
    const state = safe(node.state, NODE_STATES, "waiting");
    const g = svg("g", { class: "graph-node", "data-state": state });
    const lines = String(node.label).split("\n");
    g.appendChild(svg("title", {}, `${lines.join(" ")} ${state}`));
    g.appendChild(svg("rect", { x: p.x, y: p.y, width: NODE_W, height: NODE_H, rx: 5, class: `node ${state}` }));
    lines.slice(0, 2).forEach((line, i) => {
      const text = line.length > 28 ? line.slice(0, 27) + "…" : line;
      g.appendChild(svg("text", { x: p.x + 5, y: p.y + 15 + i * 14, class: state === "start" || state === "done" || state === "failed" ? "on-dark" : "" }, text));
    });
    area.appendChild(g);
  }
  area.setAttribute("width", width);
  area.setAttribute("height", height);
}

function matches(texts) {
  const query = document.getElementById("search").value.trim().toLowerCase();
  return !query || texts.some((t) => String(t).toLowerCase().includes(query));
}

function fill(id, rows) {
  const body = document.querySelector(`#${id} tbody`) || document.getElementById(id);
  clear(body);
  for (const cells of rows) {
    if (!matches(cells)) continue;
    body.appendChild(row(cells));
  }
}

function drawKnowledge(k) {
  const facts = document.querySelector("#facts tbody");
  clear(facts);
  let shown = 0;
  for (const f of k.facts) {
    if (!matches([f.fact, f.by, f.action])) continue;
    const tr = row([f.fact, f.by, f.action]);
    tr.className = "fact";
    facts.appendChild(tr);
    shown += 1;
  }
  document.getElementById("fact-count").textContent = `(${shown} of ${k.facts.length})`;
  fill("functions", k.functions.map(([name, value]) => [name, value]));
  fill("instances", k.instances.map(([name, type]) => [name, type]));
  const goals = document.getElementById("goals");
  clear(goals);
  for (const goal of k.goals) if (matches([goal])) goals.appendChild(el("li", "goal", goal));
  fill("changes", k.changes.map((c) => [number(c.time).toFixed(1), c.change, c.by, c.action]));
}

function drawModules(m) {
  const body = document.querySelector("#modules tbody");
  clear(body);
  for (const module of m.modules) {
    const failures = Object.entries(module.failures).map(([mode, n]) => `${mode}: ${number(n)}`).join(", ");
    const measured = module.mean_runtime === null ? "" : `${number(module.mean_runtime).toFixed(2)} s`;
    const quantiles = module.quantiles.map(([level, s]) => `q${number(level)}=${number(s).toFixed(1)} s`).join(" ");
    const declared = module.expected_runtime === null ? module.distribution : `${module.distribution} (mean ${number(module.expected_runtime).toFixed(2)} s) ${quantiles}`;
    const warnings = module.warnings.map((w) => `${w.kind}: ${w.message}`).join("; ");
    const tr = row([module.name, number(module.runs), number(module.successes), failures, measured, declared, warnings]);
    tr.className = "module";
    body.appendChild(tr);
    for (const problem of module.calibration) {
      const warning = row(["", "", "", "", "", "calibration", problem]);
      warning.className = "calibration";
      body.appendChild(warning);
    }
  }
}

function drawSupervisor(s) {
  const list = document.getElementById("attempts");
  clear(list);
  for (const attempt of s.attempts) list.appendChild(el("li", "attempt", `t=${number(attempt.time).toFixed(1)} s ${attempt.line}`));
  const result = document.getElementById("result");
  if (!s.result) {
    result.textContent = "no result yet";
    result.dataset.outcome = "none";
    return;
  }
  const achieved = s.result.goal_achieved === true;
  const replans = Math.max(0, number(s.result.attempts) - 1);
  const total = s.total_time === null ? "" : `, ${number(s.total_time).toFixed(1)} s`;
  result.textContent = `${achieved ? "goal achieved" : "goal not achieved"}: ${replans} replan(s)${total}; ${s.result.description || ""}`;
  result.dataset.outcome = achieved ? "achieved" : "failed";
}

const DRAW = { plan: drawPlan, graph: drawGraph, knowledge: drawKnowledge, modules: drawModules, supervisor: drawSupervisor };

function show(name, data) {
  if (!DRAW[name]) return;
  sections[name] = data;
  DRAW[name](data);
}

function connect() {
  const connection = document.getElementById("connection");
  const events = new EventSource("events");
  events.addEventListener("open", () => {
    connection.textContent = "live";
    connection.dataset.connected = "true";
  });
  events.addEventListener("error", () => {
    connection.textContent = "reconnecting…";
    connection.dataset.connected = "false";
  });
  events.addEventListener("snapshot", (event) => {
    const snapshot = JSON.parse(event.data);
    for (const name of Object.keys(DRAW)) if (snapshot[name]) show(name, snapshot[name]);
  });
  events.addEventListener("section", (event) => {
    const message = JSON.parse(event.data);
    show(message.section, message.data);
  });
  document.getElementById("search").addEventListener("input", () => {
    if (sections.knowledge) drawKnowledge(sections.knowledge);
  });
}

document.addEventListener("DOMContentLoaded", connect);
