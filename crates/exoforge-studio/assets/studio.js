// Exoforge Studio: plain fetch, no framework. The page only sends the panels' fields to the
// server and puts the returned HTML in place; nothing is computed here.
"use strict";
window.__exoforge = { errors: [], timings: [] };
window.addEventListener("error", (e) => window.__exoforge.errors.push(String(e.message)));
window.addEventListener("unhandledrejection", (e) => window.__exoforge.errors.push(String(e.reason)));
document.addEventListener("securitypolicyviolation", (e) => window.__exoforge.errors.push("CSP: " + e.violatedDirective + " " + e.blockedURI));

const $ = (sel, root) => (root || document).querySelector(sel);
const $$ = (sel, root) => Array.from((root || document).querySelectorAll(sel));

function bump() {
  const b = document.body;
  b.dataset.generation = String(Number(b.dataset.generation || "0") + 1);
}

function showTab(name) {
  $$("nav.tabs button").forEach((b) => b.classList.toggle("active", b.dataset.tab === name));
  $$("section.tab").forEach((s) => { s.hidden = s.id !== "tab-" + name; });
  document.body.dataset.tab = name;
}

async function post(url, data) {
  return fetch(url, { method: "POST", body: data, credentials: "same-origin" });
}

// ---- Study: every edit re-runs the study.
let pending = null;
async function recompute() {
  const form = $("#study-form");
  const data = new FormData(form);
  const t0 = performance.now();
  const res = await post("/study", data);
  const body = await res.json();
  const t1 = performance.now();
  if (res.ok) {
    const tab = document.body.dataset.tab || "torques";
    $("#results").innerHTML = body.results;
    $("#study-panel").innerHTML = body.study;
    window.__exoforge.timings.push({ round_trip_ms: t1 - t0, recompute_ms: body.recompute_ms });
    showTab(tab);
  } else {
    $$(".field-error", form).forEach((e) => e.remove());
    $$("[aria-invalid]", form).forEach((e) => e.removeAttribute("aria-invalid"));
    const field = $("#f-" + body.error.field);
    const holder = document.createElement("div");
    holder.innerHTML = body.error.html;
    const div = holder.firstElementChild;
    div.id = "err-" + body.error.field;
    if (field) {
      field.setAttribute("aria-invalid", "true");
      field.insertAdjacentElement("afterend", div);
    } else {
      $("h2", form).insertAdjacentElement("afterend", div);
    }
  }
  bump();
}

document.addEventListener("change", (e) => {
  const form = e.target.closest("#study-form");
  if (!form) return;
  if (["sex", "stature_m", "mass_kg", "bsp"].includes(e.target.name)) {
    $("#f-person").value = "table";
  }
  clearTimeout(pending);
  pending = setTimeout(() => recompute().catch((err) => window.__exoforge.errors.push(String(err))), 10);
});
document.addEventListener("submit", (e) => {
  if (e.target.id === "study-form") { e.preventDefault(); recompute(); }
});

// ---- Fragment forms: the server returns the panel's new HTML.
const panels = {
  "catalog-add": ["/catalog/add", "catalog-panel"],
  "catalog-edit": ["/catalog/edit", "catalog-panel"],
  "catalog-import": ["/catalog/import", "catalog-panel"],
  "save-form": ["/runs/save", "saved-panel"],
  "population-form": ["/population", "population-status"],
};
document.addEventListener("submit", async (e) => {
  const f = e.target;
  if (f.id === "catalog-search") {
    e.preventDefault();
    const res = await fetch("/catalog?q=" + encodeURIComponent($("#catalog-q").value));
    $("#catalog-panel").innerHTML = await res.text();
    bump();
    return;
  }
  if (f.classList.contains("pair")) {
    e.preventDefault();
    const k = f.dataset.joint;
    const res = await fetch("/design/checks?joint=" + k + "&pair=" + encodeURIComponent(f.pair.value));
    $("#compare-" + k).innerHTML = await res.text();
    bump();
    return;
  }
  const p = panels[f.id];
  if (!p) return;
  e.preventDefault();
  const res = await post(p[0], new FormData(f));
  $("#" + p[1]).innerHTML = await res.text();
  if (f.id === "population-form") pollPopulation();
  // A changed catalog changes the candidates: the study is re-run on it.
  if (res.ok && f.id.startsWith("catalog-")) { await recompute(); return; }
  bump();
});

async function pollPopulation() {
  while ($("#population-progress")) {
    await new Promise((r) => setTimeout(r, 300));
    const res = await fetch("/population");
    $("#population-status").innerHTML = await res.text();
  }
  bump();
}

// ---- Buttons: tabs, checks, compare, catalog rows, lazy panels.
document.addEventListener("click", async (e) => {
  const t = e.target.closest("button, th[data-sort]");
  if (!t) return;
  if (t.dataset.tab) { showTab(t.dataset.tab); return; }
  if (t.matches("th[data-sort]")) { sortBy(t); return; }
  if (t.classList.contains("checks")) {
    const row = t.closest("tr");
    const next = row.nextElementSibling;
    if (next && next.classList.contains("expanded")) { next.remove(); return; }
    const res = await fetch("/design/checks?joint=" + t.dataset.joint + "&index=" + t.dataset.index);
    const tr = document.createElement("tr");
    tr.className = "expanded";
    tr.innerHTML = "<td colspan=\"10\"></td>";
    tr.firstElementChild.innerHTML = await res.text();
    row.insertAdjacentElement("afterend", tr);
    bump();
  } else if (t.classList.contains("compare")) {
    const k = t.dataset.joint;
    const picked = $$("#cand-" + k + " input.pick:checked").map((c) => c.value);
    const res = await fetch("/design/compare?joint=" + k + "&indices=" + picked.join(","));
    $("#compare-" + k).innerHTML = await res.text();
    bump();
  } else if (t.classList.contains("show-part")) {
    const row = t.closest("tr");
    const next = row.nextElementSibling;
    if (next && next.classList.contains("expanded")) { next.remove(); return; }
    const res = await fetch("/catalog/part?key=" + encodeURIComponent(t.dataset.key));
    const tr = document.createElement("tr");
    tr.className = "expanded";
    tr.innerHTML = "<td colspan=\"7\"></td>";
    tr.firstElementChild.innerHTML = await res.text();
    row.insertAdjacentElement("afterend", tr);
    bump();
  } else if (t.classList.contains("remove-part")) {
    if (!window.confirm("Remove " + t.dataset.key + " from the catalog?")) return;
    const d = new FormData();
    d.append("key", t.dataset.key);
    const res = await post("/catalog/remove", d);
    $("#catalog-panel").innerHTML = await res.text();
    if (res.ok) { await recompute(); return; }
    bump();
  } else if (t.dataset.load) {
    const res = await fetch(t.dataset.load);
    $("#" + t.dataset.into).innerHTML = await res.text();
    bump();
  }
});

// ---- Candidate tables: filter and sort on the rows the server rendered.
function sortBy(th) {
  const table = th.closest("table");
  const i = Array.from(th.parentNode.children).indexOf(th);
  const asc = th.dataset.dir !== "asc";
  th.dataset.dir = asc ? "asc" : "desc";
  const num = th.dataset.sort === "num";
  const key = (tr) => {
    const v = tr.children[i].textContent.trim();
    if (!num) return v.toLowerCase();
    const x = parseFloat(v);
    return Number.isFinite(x) ? x : Infinity;
  };
  const body = table.tBodies[0];
  $$("tr.expanded", body).forEach((r) => r.remove());
  const rows = Array.from(body.rows);
  rows.sort((a, b) => (key(a) < key(b) ? -1 : key(a) > key(b) ? 1 : 0) * (asc ? 1 : -1));
  rows.forEach((r) => body.appendChild(r));
}

function applyFilter(tableId) {
  const text = ($("input.filter[data-table='" + tableId + "']").value || "").toLowerCase();
  const passing = $("input.passing-only[data-table='" + tableId + "']").checked;
  $$("#" + tableId + " tbody tr").forEach((tr) => {
    if (tr.classList.contains("expanded")) return;
    const ok = (!text || tr.textContent.toLowerCase().includes(text)) && (!passing || tr.classList.contains("pass"));
    tr.hidden = !ok;
  });
}
document.addEventListener("input", (e) => {
  if (e.target.matches("input.filter")) applyFilter(e.target.dataset.table);
});
document.addEventListener("change", (e) => {
  if (e.target.matches("input.passing-only")) applyFilter(e.target.dataset.table);
});

document.addEventListener("DOMContentLoaded", () => {
  showTab(location.search.includes("run=") ? "saved" : "torques");
  document.body.dataset.ready = "1";
});
