// The portfolio page: lists fabrics from /api/v1/fabrics and shows a fabric's solver material,
// or why there is none. Plain DOM, no framework, no CDN.
"use strict";

const tbody = document.querySelector("#fabrics tbody");
const statusLine = document.getElementById("status");
const detail = document.getElementById("detail");

function cell(text, className) {
  const td = document.createElement("td");
  if (text === null || text === undefined || text === "") {
    td.textContent = "—";
    td.className = "missing";
  } else {
    td.textContent = text;
    if (className) td.className = className;
  }
  return td;
}

function bending(b) {
  const parts = [b.warp, b.weft, b.value].map((v) => (v === null ? "—" : String(v)));
  return parts.every((p) => p === "—") ? null : parts.join(" / ");
}

async function showMaterial(fabric) {
  const res = await fetch(fabric.links.material);
  const body = await res.json();
  detail.textContent = res.ok
    ? `${fabric.name}: solver material (SI)\n` + JSON.stringify(body, null, 2)
    : `${fabric.name}: ${body.title}\n${body.detail || ""}\n\n` + (body.unavailable || []).join("\n");
}

async function load(params) {
  statusLine.textContent = "loading…";
  const res = await fetch("/api/v1/fabrics?" + params.toString());
  const body = await res.json();
  if (!res.ok) {
    statusLine.textContent = `${body.title}: ${body.detail || ""}`;
    return;
  }
  tbody.replaceChildren();
  for (const f of body.items) {
    const tr = document.createElement("tr");
    tr.append(cell(f.name), cell(f.composition), cell(f.weave), cell(f.measurement),
              cell(f.kes.W.value, "num"), cell(bending(f.kes.B), "num"));
    const td = document.createElement("td");
    const button = document.createElement("button");
    button.className = "link";
    button.textContent = "show";
    button.addEventListener("click", () => showMaterial(f));
    td.append(button);
    tr.append(td);
    tbody.append(tr);
  }
  statusLine.textContent = `${body.total} fabrics`;
}

document.getElementById("filters").addEventListener("submit", (event) => {
  event.preventDefault();
  const params = new URLSearchParams();
  for (const [k, v] of new FormData(event.target)) if (v) params.set(k, v);
  load(params);
});
load(new URLSearchParams());
