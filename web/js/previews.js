// Small 3D previews of stored and uploaded models, and the notices that stand
// in for a picture or an answer that could not be had.
import * as api from "./api.js";
import { h, fill } from "./dom.js";
import { decodeMesh } from "./mesh_codec.js";
import { Placed, View, colours, marker } from "./viewer.js";

/// Vertices of the copy a grid preview draws, and of the copy the explain
/// view and the model page draw.
export const previewVertices = 1500;
export const detailVertices = 8000;

// Decoded meshes by "id:size", least recently used first (a Map keeps
// insertion order); a few hundred previews' worth, so that browsing a large
// collection does not keep every mesh it ever showed.
const cache = new Map();
const cacheEntries = 400;

/// The decoded display mesh of stored model `id`, fetched once per size.
export function storedMesh(id, maxVertices) {
  const key = id + ":" + maxVertices;
  let pending = cache.get(key);
  if (pending) {
    cache.delete(key);
  } else {
    pending = api.storedMesh(id, maxVertices).then(decodeMesh);
    pending.catch(() => cache.delete(key));
  }
  cache.set(key, pending);
  while (cache.size > cacheEntries) cache.delete(cache.keys().next().value);
  return pending;
}

/// An API error (or any error) as the page shows it: the API's code and its
/// message, verbatim.
export function errorText(e) {
  if (e instanceof api.ApiError) return (e.status ? "HTTP " + e.status + " " : "") + e.code + ": " + e.message;
  return String(e?.message ?? e);
}

export function notice(element, e) {
  fill(element, errorText(e));
  element.hidden = false;
  return element;
}

/// Zoom and reset buttons for a large view, for those who use neither the
/// wheel nor the keys.
export function viewTools(view) {
  const tool = (text, label, act) => h("button", { type: "button", "aria-label": label, title: label, onclick: act }, text);
  return h("div", { class: "view-tools" },
    tool("−", "Zoom out", () => view.zoom(1.15)), tool("+", "Zoom in", () => view.zoom(1 / 1.15)),
    tool("Reset", "Reset the view", () => view.reset()));
}

/// A canvas showing `meshPromise` (turnable), with `points` (an array or a
/// promise of one) marked when given.
/// The view is returned at once; a failure replaces the picture by its message.
export function preview(meshPromise, { colour = colours.plain, points = null, label = "3D preview", className = "thumb" } = {}) {
  const canvas = h("canvas", { class: className });
  const box = h("div", { class: className + "-box" }, canvas);
  const view = new View(canvas, { label, distance: 3.6, wheelZooms: className !== "thumb" });
  if (className !== "thumb") box.append(viewTools(view));
  Promise.all([meshPromise, points ?? []]).then(
    ([mesh, shown]) => {
      const placed = new Placed(mesh, colour);
      for (const p of shown) marker(placed, p, { size: 0.05 });
      view.add(placed);
      canvas.dataset.vertices = String(mesh.positions.length / 3);
    },
    (e) => {
      box.append(h("p", { class: "error small", role: "alert" }, errorText(e)));
      canvas.dataset.failed = "1";
    },
  );
  return { box, view };
}
