// Browse: the stored models a page at a time, filtered by label or by a part
// of the name; and a model's own page with its topological points and the
// summary of its descriptor.
import * as api from "./api.js";
import { h, fill, fixed, count } from "./dom.js";
import { detailVertices, preview, storedMesh, notice } from "./previews.js";
import { card } from "./search.js";

export const pageSize = 24;

// Whether the name field had the focus when it changed the address, so that
// the redrawn view gives it back (typing goes on).
let typing = false;

function hashFor(params) {
  return "#/browse" + api.query(params);
}

export async function showBrowse(main, params) {
  const label = params.get("label") ?? "";
  const name = params.get("name") ?? "";
  const offset = Math.max(0, Number(params.get("offset")) || 0);
  const labelSelect = h("select", { id: "label-filter" }, h("option", { value: "" }, "any label"));
  const nameInput = h("input", { type: "search", id: "name-filter", value: name, placeholder: "part of a name", autocomplete: "off" });
  const go = (changes) => {
    const next = { label: labelSelect.value, name: nameInput.value, offset: 0, ...changes };
    location.hash = hashFor({ label: next.label, name: next.name, offset: next.offset || undefined });
  };
  labelSelect.addEventListener("change", () => go({}));
  // Typing filters too, once the typist pauses.
  let pause = null;
  nameInput.addEventListener("input", () => {
    clearTimeout(pause);
    pause = setTimeout(() => {
      typing = document.activeElement === nameInput;
      go({});
    }, 400);
  });
  const filters = h("form", { class: "filters", role: "search", onsubmit: (e) => { e.preventDefault(); go({}); } },
    h("label", { for: "label-filter" }, "Label"), labelSelect,
    h("label", { for: "name-filter" }, "Name"), nameInput,
    h("button", { type: "submit" }, "Filter"));
  const errorBox = h("p", { class: "error", role: "alert", hidden: true });
  const grid = h("ol", { class: "grid models", "aria-label": "Stored models" });
  const pager = h("nav", { class: "pager", "aria-label": "Pages" });
  fill(main, h("section", { class: "browse", "aria-labelledby": "browse-title" },
    h("h1", { id: "browse-title" }, "The collection"), filters, errorBox, pager, grid));
  if (typing) {
    typing = false;
    nameInput.focus();
    nameInput.setSelectionRange(nameInput.value.length, nameInput.value.length);
  }

  api.labels().then(({ labels }) => {
    for (const row of labels) {
      if (row.label === null) continue;
      labelSelect.append(h("option", { value: row.label, selected: row.label === label }, row.label + " (" + row.models + ")"));
    }
  }, (e) => notice(errorBox, e));

  let page;
  try {
    page = await api.models({ offset, limit: pageSize, label: label || undefined, name: name.trim() || undefined });
  } catch (e) {
    notice(errorBox, e);
    return;
  }
  for (const m of page.models) {
    grid.append(h("li", {}, card(m, {
      actions: [h("a", { href: "#/model/" + m.id, class: "button primary" }, "Open"), h("a", { href: "#/similar/" + m.id }, "More like this")],
    })));
  }
  const last = Math.min(offset + page.models.length, page.total);
  pager.append(
    h("button", { type: "button", disabled: offset === 0, onclick: () => go({ label, name, offset: Math.max(0, offset - pageSize) }) }, "← Previous"),
    h("span", { class: "range" }, page.total ? count(offset + 1) + "–" + count(last) + " of " + count(page.total) : "no models match"),
    h("button", { type: "button", disabled: last >= page.total, onclick: () => go({ label, name, offset: offset + pageSize }) }, "Next →"));
}

function reportRows(report) {
  const rows = [];
  for (const [key, value] of Object.entries(report ?? {})) {
    if (value === null || typeof value === "object") continue;
    rows.push(h("dt", {}, key.replaceAll("_", " ")), h("dd", {}, typeof value === "number" && !Number.isInteger(value) ? fixed(value, 4) : String(value)));
  }
  return rows;
}

export async function showModel(main, id) {
  const errorBox = h("p", { class: "error", role: "alert", hidden: true });
  const section = h("section", { class: "model", "aria-labelledby": "model-title" },
    h("nav", { class: "crumbs" }, h("a", { href: "#/browse" }, "← collection")),
    h("h1", { id: "model-title" }, "Model " + id), errorBox);
  fill(main, section);
  let m;
  try {
    m = await api.model(id);
  } catch (e) {
    notice(errorBox, e);
    return;
  }
  const title = section.querySelector("h1");
  fill(title, m.name);
  const points = m.points ?? [];
  const { box } = preview(storedMesh(id, detailVertices), { points, label: m.name + " with its topological points", className: "detail" });
  const facts = h("dl", { class: "facts" },
    h("dt", {}, "id"), h("dd", {}, String(m.id)),
    h("dt", {}, "label"), h("dd", {}, m.label ?? "none"),
    h("dt", {}, "format"), h("dd", {}, m.format),
    h("dt", {}, "vertices"), h("dd", {}, count(m.vertices)),
    h("dt", {}, "faces"), h("dd", {}, count(m.faces)),
    h("dt", {}, "points"), h("dd", {}, m.maxima + " maxima, " + m.saddles + " saddles"),
    h("dt", {}, "stored"), h("dd", {}, m.created),
    h("dt", {}, "sha-256"), h("dd", { class: "mono", title: m.sha256 }, m.sha256.slice(0, 16) + "…"));
  const table = h("table", { class: "points" },
    h("caption", {}, "Topological points: kind, mesh vertex, normalized geodesic sum μ and curvature histogram"),
    h("thead", {}, h("tr", {}, h("th", { scope: "col" }, "#"), h("th", { scope: "col" }, "kind"), h("th", { scope: "col" }, "vertex"),
      h("th", { scope: "col" }, "μ (g_norm)"), h("th", { scope: "col" }, "curvature bands"))),
    h("tbody", {}, points.map((p, i) => h("tr", {},
      h("td", {}, String(i)), h("td", {}, h("span", { class: "swatch " + p.kind, "aria-hidden": "true" }), p.kind),
      h("td", {}, String(p.vertex)), h("td", {}, fixed(p.g_norm, 3)),
      h("td", { class: "mono" }, (p.curvature ?? []).map((c) => fixed(c, 2)).join(" "))))));
  section.append(
    h("p", { class: "summary" }, m.label ?? "no label", " · ", h("a", { href: "#/similar/" + m.id }, "more like this")),
    h("div", { class: "model-layout" }, box,
      h("div", {}, h("h2", {}, "Summary"), facts, h("h2", {}, "Mesh report"), h("dl", { class: "facts" }, reportRows(m.mesh)))),
    table);
}
