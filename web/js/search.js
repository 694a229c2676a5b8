// Search: drop or pick a mesh file (or follow "more like this" from any
// model), choose k and the method, and see the ranked results as turnable
// previews with their scores. The last search is kept for the explain view.
import * as api from "./api.js";
import { h, fill, fixed, count } from "./dom.js";
import { preview, previewVertices, detailVertices, storedMesh, notice } from "./previews.js";
import { colours } from "./viewer.js";
import { decodeMesh } from "./mesh_codec.js";

export const methods = [
  ["spectral", "spectral (default)", "the Laplace spectrum and heat kernel signatures; points matched on them"],
  ["paper", "paper (Tam et al. 2004)", "topological points matched on geodesic sums and curvature"],
  ["shapedna", "shapedna (baseline)", "eigenvalues only: no point pairs to explain"],
  ["d2", "d2 (baseline)", "a histogram of point distances: no point pairs to explain"],
];

/// The last search: {query: {kind: "upload", file} | {kind: "stored", id, name},
/// params: {k, method}, answer (the API's JSON), queryMesh (Promise of the
/// decoded display mesh), queryPoints (Promise of the query's points) and,
/// for a stored query, queryModel (Promise of GET /models/{id})}.
export let last = null;

let form = { k: 10, method: "spectral" };

/// The direct score from which a result scored by its affine copy is called a
/// stretched or sheared likeness.
const affineNoteScore = 0.9;

/// Terms shown but not part of the score (the spectral method's matched points).
const shownOnly = new Set(["points"]);

function controls(onFile, onRun) {
  const input = h("input", { type: "file", id: "mesh-file", accept: ".off,.obj,.ply,.stl", class: "visually-hidden" });
  input.addEventListener("change", () => input.files[0] && onFile(input.files[0]));
  const zone = h(
    "label",
    { class: "drop", for: "mesh-file" },
    h("strong", {}, "Drop a mesh here"),
    h("span", {}, " or choose a file (OFF, OBJ, PLY, STL)"),
  );
  for (const type of ["dragenter", "dragover"]) {
    zone.addEventListener(type, (e) => {
      e.preventDefault();
      zone.classList.add("over");
    });
  }
  zone.addEventListener("dragleave", () => zone.classList.remove("over"));
  zone.addEventListener("drop", (e) => {
    e.preventDefault();
    e.stopPropagation();
    zone.classList.remove("over");
    const file = e.dataTransfer?.files?.[0];
    if (file) onFile(file);
  });
  const k = h("input", { type: "number", id: "k", min: 1, max: 1000, value: form.k, inputmode: "numeric" });
  const method = h("select", { id: "method", "aria-describedby": "method-hint" },
    methods.map(([value, text]) => h("option", { value, selected: value === form.method }, text)));
  const hint = h("p", { class: "hint method-hint", id: "method-hint" });
  const explainMethod = () => fill(hint, methods.find(([v]) => v === method.value)?.[2] ?? "");
  method.addEventListener("change", explainMethod);
  explainMethod();
  const read = () => {
    form = { k: Number(k.value) || 10, method: method.value };
    return form;
  };
  // Re-runs the last search with other knobs; before any, there is nothing to re-run.
  const run = last ? h("button", { type: "submit" }, "Search again") : null;
  const element = h(
    "form",
    { class: "query-form", onsubmit: (e) => { e.preventDefault(); onRun(read()); } },
    input,
    zone,
    h("div", { class: "knobs" },
      h("label", { for: "k" }, "Results (k)"), k,
      h("label", { for: "method" }, "Method"), method,
      hint, run),
  );
  return { element, read };
}

/// The per-term scores, after the spectral method's direct score (the
/// query's own, before query expansion) when the answer has one.
function termsOf(result) {
  const terms = Object.entries(result.terms ?? {}).filter(([, v]) => typeof v === "number");
  return typeof result.direct === "number" ? [["direct", result.direct], ...terms] : terms;
}

/// A term's bar. Its width spans [low, 1] rather than [0, 1] (`low` the
/// lowest value of that term among the results shown, less a margin), so that
/// 0.97 and 1.00 differ visibly; the value itself is printed beside it.
function bar(name, value, low = 0) {
  const width = low < 1 ? (value - low) / (1 - low) : 1;
  const extra = shownOnly.has(name);
  return h("div", { class: extra ? "term shown-only" : "term", title: extra ? "shown, not part of the score" : null },
    h("span", { class: "term-name" }, name),
    h("span", { class: "term-bar", "aria-hidden": "true" }, h("span", { class: "term-fill", dataset: { w: fixed(Math.max(0.04, Math.min(1, width)), 3) } })),
    h("span", { class: "term-value" }, fixed(value, 3)));
}

/// Per term name, the low end of its bars over `rows` (lists of [name, value]):
/// the lowest value less a quarter of its distance to 1.
function barLows(rows) {
  const lows = {};
  for (const terms of rows)
    for (const [name, v] of terms) lows[name] = Math.min(lows[name] ?? 1, v);
  for (const name of Object.keys(lows)) lows[name] = Math.max(0, lows[name] - 0.25 * (1 - lows[name]));
  return lows;
}

/// A result or a browsed model as a card with a preview. `actions` are extra
/// elements (buttons, links) for the card's foot.
export function card(model, { rank = null, score = null, terms = [], lows = {}, note = null, via = [], actions = [] } = {}) {
  const { box } = preview(storedMesh(model.id, previewVertices), { label: "Preview of " + model.name });
  const element = h("article", { class: "card", dataset: { id: model.id } },
    box,
    h("div", { class: "card-body" },
      h("h3", { class: "name", title: model.name }, rank !== null ? h("span", { class: "rank" }, rank + ". ") : null,
        h("a", { href: "#/model/" + model.id }, model.name)),
      h("p", { class: "label" }, model.label ?? "no label"),
      score !== null ? h("p", { class: "score" }, h("span", { class: "visually-hidden" }, "score "), fixed(score, 3)) : null,
      terms.length ? h("div", { class: "terms" }, terms.map(([n, v]) => bar(n, v, lows[n] ?? 0))) : null,
      note ? h("p", { class: "note" }, note) : null,
      via.length ? h("p", { class: "via" }, "via ", via.flatMap((v, i) => [i ? ", " : "", h("a", { href: "#/model/" + v.id }, v.name)])) : null),
    h("div", { class: "actions" }, actions));
  // Bar widths through the CSSOM: the policy forbids inline style attributes.
  for (const f of element.querySelectorAll(".term-fill")) f.style.width = Number(f.dataset.w) * 100 + "%";
  return element;
}

function queryPanel(search) {
  const q = search.query;
  const title = q.kind === "upload" ? q.file.name : q.name ?? "model " + q.id;
  const { box } = preview(search.queryMesh, { colour: colours.query, points: search.queryPoints, label: "Preview of the query " + title + " with its topological points" });
  const facts = h("dl", { class: "facts" });
  const describe = (summary) => {
    facts.prepend(h("dt", {}, "vertices"), h("dd", {}, count(summary.vertices)), h("dt", {}, "faces"), h("dd", {}, count(summary.faces)),
      h("dt", {}, "points"), h("dd", {}, summary.maxima + " maxima, " + summary.saddles + " saddles"));
  };
  // An upload's answer describes it; a stored query is described by its model.
  const summary = search.answer?.query;
  if (summary?.mesh) describe({ ...summary, vertices: summary.mesh.vertices, faces: summary.mesh.faces });
  else search.queryModel?.then(describe, () => {});
  if (typeof search.answer?.took_ms === "number") facts.append(h("dt", {}, "took"), h("dd", {}, fixed(search.answer.took_ms, 0) + " ms"));
  return h("aside", { class: "query-card", "aria-label": "The query" },
    h("h2", {}, "Query"), box, h("p", { class: "name" }, title),
    q.kind === "stored" ? h("p", { class: "label" }, q.label ?? "no label") : null, facts);
}

function results(search) {
  const list = h("ol", { class: "grid results", "aria-label": "Results, best first" });
  const lows = barLows(search.answer.results.map(termsOf));
  search.answer.results.forEach((r, i) => {
    const explain = h("button", { type: "button", class: "primary", onclick: () => (location.hash = "#/explain/" + i) }, "Explain");
    list.append(h("li", {}, card(r, {
      rank: i + 1,
      score: r.score,
      terms: termsOf(r),
      lows,
      // The spectral method's terms came from the affine-normalised copies:
      // named only where the result is close enough to be that likeness
      // (a stretched copy scores about 0.97, another pose of its class 0.92;
      // a far model whose affine copy merely came out nearer is no likeness).
      note: r.affine === true && r.direct >= affineNoteScore ? "a stretched or sheared likeness: scored by the affine copies" : null,
      // Ranked by the collection: the stored models that carried its score.
      via: r.via ?? [],
      actions: [explain, h("a", { href: "#/similar/" + r.id }, "More like this")],
    })));
  });
  const heading = h("h2", { class: "results-heading" }, search.answer.results.length + " results by " + search.answer.method);
  return [heading, search.answer.results.length ? list : h("p", {}, "The collection is empty: ingest models in Admin.")];
}

function render(main, search, busy, error) {
  const c = controls(
    (file) => upload(main, file, c.read()),
    (params) => (last?.query.kind === "stored" ? stored(main, last.query.id, params) : last ? upload(main, last.query.file, params) : null),
  );
  const errorBox = h("p", { class: "error", role: "alert", hidden: true });
  const section = h("section", { class: "search", "aria-labelledby": "search-title" },
    h("h1", { id: "search-title" }, "Find models like yours"), c.element, errorBox);
  // A file dropped anywhere on the view is a query, not a page to open.
  section.addEventListener("dragover", (e) => e.preventDefault());
  section.addEventListener("drop", (e) => {
    e.preventDefault();
    const file = e.dataTransfer?.files?.[0];
    if (file) upload(main, file, c.read());
  });
  if (error) notice(errorBox, error);
  if (busy) section.append(h("p", { class: "busy", role: "status" }, busy));
  if (search?.answer) section.append(h("div", { class: "layout" }, queryPanel(search), h("div", { class: "result-column" }, results(search))));
  else if (!busy) section.append(firstView());
  fill(main, section);
  return section;
}

/// Before any search: what the view is for, and a way in without a file of
/// one's own (the first stored model as the query).
function firstView() {
  const failed = h("p", { class: "error", role: "alert", hidden: true });
  const tryStored = h("button", { type: "button", class: "primary try-stored" }, "Try a stored model");
  tryStored.addEventListener("click", async () => {
    tryStored.disabled = true;
    try {
      const page = await api.models({ limit: 1 });
      if (page.models.length) location.hash = "#/similar/" + page.models[0].id;
      else notice(failed, new Error("the collection is empty: ingest models in Admin first"));
    } catch (e) {
      notice(failed, e);
    }
    tryStored.disabled = false;
  });
  return h("div", { class: "first-view" },
    h("p", { class: "hint" }, "A model's rank does not depend on its pose, orientation, scale or tessellation. Open a result to see which of its points matched yours."),
    h("p", {}, "No mesh at hand? ", tryStored, " ranks the collection against one of its own models."),
    failed);
}

// Searches may overlap (a second file dropped before the first answer) and
// the reader may have left for another view: only the latest answer is kept,
// and it is drawn only where the search view still is.
let generation = 0;
const stillHere = (mine) => mine === generation && /^(#?\/?(search)?|#\/similar\/\d+)$/.test(location.hash.split("?")[0]);

async function upload(main, file, params) {
  const mine = ++generation;
  // An upload from "more like this" is a new search, not that model's: say
  // so in the address without a hashchange that would redraw the old one.
  if (location.hash.startsWith("#/similar/")) history.replaceState(null, "", "#/search");
  const status = render(main, null, "Searching with " + file.name + "…").querySelector(".busy");
  const search = { query: { kind: "upload", file }, params };
  search.queryMesh = api.uploadedMesh(file, detailVertices).then(decodeMesh);
  search.queryMesh.catch(() => {});
  try {
    search.answer = await api.search(file, params, (f) => {
      // Big files take a while to send; then the server reads, describes and ranks.
      status.textContent = f < 1 ? "Uploading " + file.name + ": " + Math.round(100 * f) + " %" : "Describing " + file.name + " and ranking the collection…";
    });
    search.queryPoints = Promise.resolve(search.answer.query.points ?? []);
    if (mine !== generation) return;
    last = search;
    if (stillHere(mine)) render(main, search);
  } catch (e) {
    // The previous answer is not this file's: it is not left under the error.
    if (stillHere(mine)) render(main, null, null, e);
  }
}

async function stored(main, id, params) {
  const mine = ++generation;
  render(main, null, "Searching with model " + id + "…");
  const search = { query: { kind: "stored", id }, params };
  try {
    search.answer = await api.similar(id, params);
    search.query.name = search.answer.query.name;
    search.query.label = search.answer.query.label;
    search.queryMesh = storedMesh(id, detailVertices);
    search.queryMesh.catch(() => {});
    search.queryModel = api.model(id);
    search.queryPoints = search.queryModel.then((m) => m.points ?? []);
    search.queryPoints.catch(() => {});
    if (mine !== generation) return;
    last = search;
    if (stillHere(mine)) render(main, search);
  } catch (e) {
    if (stillHere(mine)) render(main, null, null, e);
  }
}

export function showSearch(main) {
  render(main, last);
}

export function showSimilar(main, id, params) {
  if (last?.query.kind === "stored" && last.query.id === id) return render(main, last);
  stored(main, id, { ...form, ...(params.get("k") ? { k: Number(params.get("k")) } : {}), ...(params.get("method") ? { method: params.get("method") } : {}) });
}

