// Why a result matched: the query and the result side by side in 3D, turned
// together, their topological points coloured by kind, a line for each matched
// pair coloured by its similarity (hover a line or a row for the figure), and
// the points left unmatched drawn hollow.
import * as api from "./api.js";
import { h, fill, fixed } from "./dom.js";
import { detailVertices, preview, previewVertices, storedMesh, notice, viewTools } from "./previews.js";
import { last } from "./search.js";
import { Links, Placed, View, colours, marker, similarityColour } from "./viewer.js";

const gap = 1.02; // half the distance between the two models' centres

function legend(pairing) {
  const swatch = (cls, text) => h("li", {}, h("span", { class: "swatch " + cls, "aria-hidden": "true" }), text);
  return h("ul", { class: "legend", "aria-label": "Legend" },
    swatch("maximum", "maximum (tip of a protrusion)"),
    swatch("saddle", "saddle (where branches meet)"),
    pairing ? swatch("hollow", "hollow: no partner") : null,
    pairing ? swatch("ramp", "rod: similarity of the pair, red ≤ 0.5 to green 1") : null);
}

function unmatched(points, used) {
  return points.map((p, i) => ({ ...p, index: i })).filter((p) => !used.has(p.index));
}

/// The stored models through which the collection reached the result (its
/// `via`), as thumbnails; nothing for a result ranked by the query alone.
function viaStrip(result) {
  const via = result.via ?? [];
  if (!via.length) return null;
  return h("section", { class: "via-strip", "aria-labelledby": "via-title" },
    h("h2", { id: "via-title" }, "Reached through"),
    h("p", { class: "via-why" }, "The collection ranked this result by these stored models: each is near the query's nearest models and near the result."),
    h("ul", {}, via.map((v) => h("li", {},
      preview(storedMesh(v.id, previewVertices), { label: "Preview of " + v.name }).box,
      h("a", { href: "#/model/" + v.id }, v.name)))));
}

export async function showExplain(main, rank) {
  const search = last;
  const result = search?.answer?.results?.[rank];
  if (!result) {
    fill(main, h("section", { class: "explain" }, h("h1", {}, "Explain a match"),
      h("p", {}, "There is no search to explain yet. "), h("a", { href: "#/search" }, "Search first.")));
    return;
  }
  const queryName = search.query.kind === "upload" ? search.query.file.name : search.query.name;
  const errorBox = h("p", { class: "error", role: "alert", hidden: true });
  const canvas = h("canvas", { class: "explain-canvas" });
  const tip = h("div", { class: "tip", role: "status", hidden: true });
  const stage = h("div", { class: "stage" }, canvas, tip,
    h("p", { class: "caption" }, h("span", { class: "caption-query" }, "query: ", queryName), h("span", { class: "caption-model" }, "result: ", result.name)));
  const side = h("aside", { class: "pairs-panel" }, legend(api.explains(search.answer.method)), h("p", { class: "busy" }, "Loading both models…"));
  const section = h("section", { class: "explain", "aria-labelledby": "explain-title" },
    h("nav", { class: "crumbs" }, h("a", { href: search.query.kind === "stored" ? "#/similar/" + search.query.id : "#/search" }, "← results")),
    h("h1", { id: "explain-title" }, "Why ", h("q", {}, result.name), " matched ", h("q", {}, queryName)),
    h("p", { class: "summary" }, "rank " + (rank + 1) + " of " + search.answer.results.length + " by " + search.answer.method +
      ", score " + fixed(result.score, 3),
      Object.entries(result.terms ?? {}).map(([name, value]) => " · " + name + " " + fixed(value, 3))),
    h("nav", { class: "steps", "aria-label": "Other results" },
      rank > 0 ? h("a", { href: "#/explain/" + (rank - 1) }, "← result " + rank) : null,
      rank + 1 < search.answer.results.length ? h("a", { href: "#/explain/" + (rank + 1) }, "result " + (rank + 2) + " →") : null,
      h("a", { href: "#/similar/" + result.id }, "more like this"), h("a", { href: "#/model/" + result.id }, "model page")),
    errorBox, h("div", { class: "explain-layout" }, stage, side), viaStrip(result));
  fill(main, section);

  const view = new View(canvas, { label: "The query (first) and the result (second), turned together", distance: 3.6, background: "#f7f7f5" });
  stage.append(viewTools(view));
  let queryMesh, modelMesh, queryPoints, model;
  try {
    [queryMesh, modelMesh, queryPoints, model] = await Promise.all([
      search.queryMesh, storedMesh(result.id, detailVertices), search.queryPoints, api.model(result.id)]);
  } catch (e) {
    notice(errorBox, e);
    side.querySelector(".busy")?.remove();
    return;
  }
  if (!canvas.isConnected) return;
  const a = new Placed(queryMesh, colours.query);
  const b = new Placed(modelMesh, colours.model);
  const modelPoints = model.points ?? [];
  const pairs = (result.pairs ?? []).filter((p) => p.a < queryPoints.length && p.b < modelPoints.length);
  const usedA = new Set(pairs.map((p) => p.a)), usedB = new Set(pairs.map((p) => p.b));
  // A method without pairs leaves no point "unmatched": it never paired any.
  const pairing = api.explains(search.answer.method);
  const markersA = queryPoints.map((p, i) => marker(a, p, { matched: !pairing || usedA.has(i) }));
  const markersB = modelPoints.map((p, i) => marker(b, p, { matched: !pairing || usedB.has(i) }));
  view.add(a);
  view.add(b);
  const links = new Links(view.scene, pairs.length);
  let highlighted = null;
  let tipAnchor = null; // the pointer's place when it chose the pair
  let ends = []; // screen positions of each pair's two ends, after the last draw

  view.layout = (aspect) => {
    const wide = aspect >= 1.05;
    a.turn.position.set(wide ? -gap : 0, wide ? 0 : gap, 0);
    b.turn.position.set(wide ? gap : 0, wide ? 0 : -gap, 0);
    view.extent = wide ? { w: gap + 1.0, h: 0.95 } : { w: 0.95, h: gap + 1.0 };
    stage.classList.toggle("stacked", !wide);
  };
  view.beforeDraw = () => {
    view.scene.updateMatrixWorld(true);
    pairs.forEach((p, i) => {
      const from = a.world(queryPoints[p.a].position), to = b.world(modelPoints[p.b].position);
      links.set(i, from, to, i === highlighted ? colours.highlight : similarityColour(p.similarity), i === highlighted ? 1.8 : 1);
    });
  };
  view.afterDraw = () => {
    ends = pairs.map((p) => [view.screen(a.world(queryPoints[p.a].position)), view.screen(b.world(modelPoints[p.b].position))]);
    canvas.dataset.pairs = String(pairs.length);
    stage.dataset.ready = "1";
  };

  const rows = [];
  function highlight(i, anchor) {
    if (highlighted !== null) {
      const p = pairs[highlighted];
      markersA[p.a].scale.divideScalar(1.4);
      markersB[p.b].scale.divideScalar(1.4);
      rows[highlighted]?.classList.remove("on");
    }
    highlighted = i;
    if (i === null) {
      tip.hidden = true;
    } else {
      const p = pairs[i];
      markersA[p.a].scale.multiplyScalar(1.4);
      markersB[p.b].scale.multiplyScalar(1.4);
      rows[i]?.classList.add("on");
      fill(tip, p.kind + ": query point " + p.a + " ↔ result point " + p.b + ", similarity " + fixed(p.similarity, 3));
      tip.hidden = false;
    }
    tipAnchor = anchor ?? null;
    placeTip();
    view.redraw();
  }

  /// The tooltip beside the pointer, or, for a pair chosen in the list, in
  /// the view's top left corner, where it hides neither model.
  function placeTip() {
    if (highlighted === null) return;
    const at = tipAnchor ?? { x: 0, y: 48 };
    tip.style.left = Math.round(Math.max(4, Math.min(at.x + 12, canvas.clientWidth - 224))) + "px";
    tip.style.top = Math.round(Math.max(at.y - 44, 4)) + "px";
  }

  function nearest(x, y) {
    let best = null, bestDistance = 9;
    ends.forEach(([p, q], i) => {
      const dx = q.x - p.x, dy = q.y - p.y;
      const t = Math.max(0, Math.min(1, ((x - p.x) * dx + (y - p.y) * dy) / (dx * dx + dy * dy || 1)));
      const d = Math.hypot(x - (p.x + t * dx), y - (p.y + t * dy));
      if (d < bestDistance) [best, bestDistance] = [i, d];
    });
    return best;
  }
  canvas.addEventListener("pointermove", (e) => {
    if (e.buttons) return;
    const r = canvas.getBoundingClientRect();
    const x = e.clientX - r.left, y = e.clientY - r.top;
    const i = nearest(x, y);
    if (i !== highlighted) highlight(i, i === null ? null : { x, y });
  });
  canvas.addEventListener("pointerleave", () => highlighted !== null && highlight(null));

  side.querySelector(".busy")?.remove();
  const hint = h("p", { class: "hint" }, "Drag to turn both models; the wheel, a pinch or + and − zoom; 0 resets." +
    (pairing ? " Hover a rod, or hover or focus a pair, for its similarity." : ""));
  if (!pairing) {
    side.append(
      h("p", {}, "Method " + search.answer.method + " compares whole shapes and pairs no points; their points are shown for reference (" +
        queryPoints.length + " in the query, " + modelPoints.length + " in the result). Search with spectral or paper to see pairs."),
      hint);
    canvas.dataset.unmatched = "0";
    view.redraw();
    return;
  }
  const list = h("ol", { class: "pairs", "aria-label": "Matched pairs" });
  pairs.forEach((p, i) => {
    const row = h("button", { type: "button", class: "pair " + p.kind, dataset: { pair: i },
      onmouseenter: () => highlight(i), onmouseleave: () => highlight(null), onfocus: () => highlight(i), onblur: () => highlight(null) },
      h("span", { class: "swatch " + p.kind, "aria-hidden": "true" }),
      h("span", {}, p.kind + " " + p.a + " ↔ " + p.b),
      h("span", { class: "sim" }, fixed(p.similarity, 3)));
    const fillBar = h("span", { class: "sim-bar", "aria-hidden": "true" });
    fillBar.style.background = "#" + similarityColour(p.similarity).getHexString();
    fillBar.style.width = Math.round(Math.max(0, Math.min(1, p.similarity)) * 100) + "%";
    row.append(fillBar);
    rows.push(row);
    list.append(h("li", {}, row));
  });
  const loneA = unmatched(queryPoints, usedA), loneB = unmatched(modelPoints, usedB);
  const lone = (title, points) => h("div", { class: "lone" }, h("h3", {}, title + " (" + points.length + ")"),
    points.length ? h("p", {}, points.map((p) => p.kind + " " + p.index).join(", ")) : h("p", {}, "none"));
  side.append(
    h("h2", {}, pairs.length + " matched pairs"),
    pairs.length ? list : h("p", {}, "No pairs to show."),
    h("h2", {}, "Unmatched points"),
    lone("in the query", loneA), lone("in the result", loneB),
    hint);
  canvas.dataset.unmatched = String(loneA.length + loneB.length);
  view.redraw();
}

