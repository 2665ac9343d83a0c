// The hexa panel's page: one WebSocket to the hexa_panel node (protocol: hexa_panel/protocol.py).
"use strict";

const WINDOW = 200;          // samples kept in each plot (10 s at 20 Hz)
let ws = null;
let nextId = 1;
let editable = [];           // the nodes whose parameters the panel edits (from the node's hello)

const $ = (id) => document.getElementById(id);
const fmt = (values, digits) => values === null ? "-" : values.map((v) => v.toFixed(digits)).join("  ");

function plot(id, title, labels) {
  const series = [{}].concat(labels.map((label, k) => ({label, stroke: `hsl(${(k * 47) % 360}, 70%, 40%)`})));
  const data = [[]].concat(labels.map(() => []));
  const chart = new uPlot({title, width: 640, height: 200, series, scales: {x: {time: true}}}, data, $(id));
  return {chart, data};
}

const plots = {
  joints: plot("plot-joints", "arm angles theta and theta_r [rad]",
               [1, 2, 3, 4, 5, 6].flatMap((i) => [`theta_${i}`, `theta_r${i}`])),
  pose: plot("plot-pose", "plate position x_c and x_d [m]", ["x", "y", "z", "x_d", "y_d", "z_d"]),
  wrench: plot("plot-wrench", "F/T wrench [N, N m]", ["Fx", "Fy", "Fz", "Tx", "Ty", "Tz"]),
};

function push(p, t, values) {
  p.data[0].push(t);
  values.forEach((v, k) => p.data[k + 1].push(v));
  if (p.data[0].length > WINDOW) p.data.forEach((column) => column.shift());
  p.chart.setData(p.data);
}

function onState(s) {
  $("joints").textContent = fmt(s.joints, 4);
  $("pose").textContent = fmt(s.pose, 5);
  $("wrench").textContent = fmt(s.wrench, 3);
  const lines = Object.entries(s.status).sort().map(([name, st]) => {
    const level = ["OK", "WARN", "ERROR", "STALE"][st.level] || st.level;
    const extra = Object.entries(st.values).filter(([k]) => ["mode", "phase", "safety", "iteration"].includes(k))
      .map(([k, v]) => `${k}=${v}`).join(" ");
    return `${name}: ${level} ${st.message}${extra ? " (" + extra + ")" : ""}`;
  });
  $("state").textContent = lines.join("\n");
  // a value not (yet) there is a gap: null, as uPlot takes it; a NaN first in a series made the scale's range NaN,
  // and the plot empty (report/panel_touch.png: the plate's position before the first x_d)
  const none6 = [null, null, null, null, null, null];
  if (s.joints) {
    const ref = s.reference || none6;
    push(plots.joints, s.time, s.joints.flatMap((v, k) => [v, ref[k]]));
  }
  if (s.pose) push(plots.pose, s.time, s.pose.slice(0, 3).concat((s.desired || none6).slice(0, 3)));
  if (s.wrench) push(plots.wrench, s.time, s.wrench);
  const body = $("iterations").querySelector("tbody");
  if (body.rows.length !== s.iterations.length) {
    body.innerHTML = "";
    for (const row of s.iterations) {
      const tr = body.insertRow();
      for (const key of ["iteration", "damping", "stiffness", "peak_force", "final_force"]) {
        const v = row[key];
        tr.insertCell().textContent = typeof v === "number" ? v.toFixed(key === "iteration" ? 0 : 3) : String(v);
      }
    }
  }
}

function showReply(r) {
  $("message").textContent = r.message;
  $("message").className = r.ok ? "" : "refused";
}

function send(request) {
  request.id = nextId++;
  request.token = $("token").value;
  ws.send(JSON.stringify(request));
}

function renderParameters(nodes) {
  const root = $("parameters");
  // what the operator typed and has not applied survives a refresh of the list
  const typed = new Map([...root.querySelectorAll("input.dirty")].map((i) => [i.dataset.testid, i.value]));
  root.innerHTML = "";
  for (const [node, params] of Object.entries(nodes)) {
    const table = document.createElement("table");
    table.createCaption().textContent = node;
    for (const p of params) {
      if (p.type === "other") continue;
      const tr = table.insertRow();
      tr.insertCell().textContent = p.name;
      tr.title = p.description;
      const input = document.createElement("input");
      input.value = String(p.value);
      input.disabled = p.read_only;
      input.dataset.testid = `param-${node.slice(1)}-${p.name}`;
      input.setAttribute("data-testid", input.dataset.testid);
      input.dataset.node = node;
      input.dataset.name = p.name;
      input.dataset.type = p.type;
      input.addEventListener("input", () => input.classList.add("dirty"));
      if (typed.has(input.dataset.testid)) {
        input.value = typed.get(input.dataset.testid);
        input.classList.add("dirty");
      }
      tr.insertCell().appendChild(input);
    }
    root.appendChild(table);
  }
}

function parseValue(input) {
  const text = input.value.trim();
  if (input.dataset.type === "bool") return text === "true";
  if (input.dataset.type === "integer") return parseInt(text, 10);
  if (input.dataset.type === "double") return Number(text);
  return text;
}

function connect() {
  ws = new WebSocket(`ws://${location.host}/ws`);
  ws.onopen = () => { $("link").textContent = "connected"; send({op: "list_parameters"}); };
  ws.onclose = () => { $("link").textContent = "disconnected: retrying"; setTimeout(connect, 1000); };
  ws.onmessage = (event) => {
    const m = JSON.parse(event.data);
    if (m.type === "state") onState(m);
    else if (m.type === "reply") showReply(m);
    else if (m.type === "parameters") {
      renderParameters(m.nodes);
      // nodes still starting: ask again until every editable node answers
      if (Object.keys(m.nodes).length < editable.length) setTimeout(() => send({op: "list_parameters"}), 2000);
    } else if (m.type === "hello") {
      editable = m.editable;
      if (m.token_required) $("token").placeholder = "required: commands need it";
    }
  };
}

for (const button of document.querySelectorAll("button[data-action]")) {
  button.addEventListener("click", () => send({op: "action", action: button.dataset.action}));
}
$("reload-parameters").addEventListener("click", () => send({op: "list_parameters"}));
$("apply").addEventListener("click", () => {
  for (const input of document.querySelectorAll("#parameters input.dirty")) {
    send({op: "set_parameter", node: input.dataset.node, name: input.dataset.name, value: parseValue(input)});
    input.classList.remove("dirty");
  }
  send({op: "list_parameters"});   // the values the nodes hold now: a refused one shows the old value again
});
connect();
