// Admin: the token stays in this tab's sessionStorage (never in a URL, never
// in localStorage); several files are ingested one after the other, each with
// its progress and the API's answer; models are deleted with a confirming
// second press.
import * as api from "./api.js";
import { h, fill, count } from "./dom.js";
import { errorText } from "./previews.js";

const tokenKey = "topomatch.admin-token";

const token = () => sessionStorage.getItem(tokenKey) ?? "";

/// Tells the page's bar that the collection's size moved (app.js listens).
const collectionChanged = () => window.dispatchEvent(new Event("topomatch:collection-changed"));

function tokenForm(onChange) {
  const input = h("input", { type: "password", id: "admin-token", autocomplete: "off", spellcheck: "false", value: token() });
  const state = h("span", { class: "token-state", role: "status" }, token() ? "A token is kept for this tab." : "No token kept.");
  const save = (e) => {
    e.preventDefault();
    if (input.value) sessionStorage.setItem(tokenKey, input.value);
    else sessionStorage.removeItem(tokenKey);
    state.textContent = token() ? "A token is kept for this tab." : "No token kept.";
    onChange();
  };
  const forget = () => {
    sessionStorage.removeItem(tokenKey);
    input.value = "";
    state.textContent = "No token kept.";
    onChange();
  };
  return h("form", { class: "token", onsubmit: save },
    h("label", { for: "admin-token" }, "Admin token"), input,
    h("button", { type: "submit" }, "Use token"), h("button", { type: "button", onclick: forget }, "Forget"), state,
    h("p", { class: "hint" }, "Kept in this tab's session storage until the tab closes; sent only as an Authorization header."));
}

function ingestForm(onDone) {
  const input = h("input", { type: "file", id: "ingest-files", multiple: true, accept: ".off,.obj,.ply,.stl" });
  const label = h("input", { type: "text", id: "ingest-label", placeholder: "optional", autocomplete: "off" });
  const name = h("input", { type: "text", id: "ingest-name", placeholder: "the file's name", autocomplete: "off" });
  const list = h("ol", { class: "uploads", "aria-label": "Ingest progress" });
  let dropped = [];
  const zone = h("div", { class: "drop small" }, "or drop files here");
  zone.addEventListener("dragover", (e) => { e.preventDefault(); zone.classList.add("over"); });
  zone.addEventListener("dragleave", () => zone.classList.remove("over"));
  zone.addEventListener("drop", (e) => {
    e.preventDefault();
    zone.classList.remove("over");
    dropped = [...(e.dataTransfer?.files ?? [])];
    fill(zone, dropped.length + " files dropped: press Ingest");
  });
  const run = async (e) => {
    e.preventDefault();
    const files = dropped.length ? dropped : [...input.files];
    dropped = [];
    fill(list);
    const rows = files.map((file) => {
      const bar = h("progress", { max: 1, value: 0, "aria-label": "upload of " + file.name });
      const result = h("span", { class: "result" }, "waiting");
      const row = h("li", { dataset: { file: file.name } }, h("span", { class: "file" }, file.name), bar, result);
      list.append(row);
      return { file, bar, result, row };
    });
    for (const r of rows) {
      r.result.textContent = "uploading";
      try {
        const { status, body } = await api.ingest(r.file, { token: token(), label: label.value.trim() || undefined,
          name: files.length === 1 ? name.value.trim() : undefined }, (f) => (r.bar.value = f));
        r.bar.value = 1;
        r.row.classList.add("ok");
        r.row.dataset.id = body.id;
        if (status === 201) collectionChanged();
        fill(r.result, status === 201 ? "stored as " : "already stored as ", h("a", { href: "#/model/" + body.id }, "model " + body.id));
      } catch (err) {
        r.row.classList.add("failed");
        r.result.textContent = errorText(err);
        r.result.setAttribute("role", "alert");
      }
    }
    onDone();
  };
  return h("form", { class: "ingest", onsubmit: run },
    h("h2", {}, "Ingest"),
    h("div", { class: "row" }, h("label", { for: "ingest-files" }, "Mesh files"), input, zone),
    h("div", { class: "row" }, h("label", { for: "ingest-label" }, "Label"), label,
      h("label", { for: "ingest-name" }, "Name (one file)"), name),
    h("button", { type: "submit", class: "primary" }, "Ingest"), list);
}

function deleteList() {
  const filter = h("input", { type: "search", id: "admin-filter", placeholder: "part of a name", autocomplete: "off" });
  const errorBox = h("p", { class: "error", role: "alert", hidden: true });
  const table = h("tbody");
  const range = h("span", { class: "range" });
  let offset = 0;
  let loads = 0; // only the latest load fills the table: an older answer may come last
  async function load() {
    const mine = ++loads;
    errorBox.hidden = true;
    try {
      const page = await api.models({ offset, limit: 20, name: filter.value.trim() || undefined });
      if (mine !== loads) return;
      fill(table, page.models.map((m) => row(m)));
      fill(range, page.total ? count(offset + 1) + "–" + count(offset + page.models.length) + " of " + count(page.total) : "no models");
      prev.disabled = offset === 0;
      next.disabled = offset + page.models.length >= page.total;
    } catch (e) {
      if (mine !== loads) return;
      fill(errorBox, errorText(e));
      errorBox.hidden = false;
    }
  }
  function row(m) {
    const outcome = h("span", { class: "result" });
    const button = h("button", { type: "button", class: "danger", dataset: { id: m.id } }, "Delete");
    button.addEventListener("click", async () => {
      if (button.dataset.armed !== "1") {
        button.dataset.armed = "1";
        button.textContent = "Confirm delete " + m.id;
        return;
      }
      button.disabled = true;
      try {
        await api.remove(m.id, token());
        outcome.textContent = "deleted";
        tr.classList.add("removed");
        button.remove();
        collectionChanged();
      } catch (e) {
        outcome.textContent = errorText(e);
        outcome.setAttribute("role", "alert");
        button.disabled = false;
        button.dataset.armed = "";
        button.textContent = "Delete";
      }
    });
    const tr = h("tr", { dataset: { id: m.id } }, h("td", {}, String(m.id)), h("td", { class: "name" }, m.name), h("td", {}, m.label ?? ""),
      h("td", {}, button, " ", outcome));
    return tr;
  }
  const prev = h("button", { type: "button", onclick: () => { offset = Math.max(0, offset - 20); load(); } }, "← Previous");
  const next = h("button", { type: "button", onclick: () => { offset += 20; load(); } }, "Next →");
  const element = h("section", { class: "remove", "aria-labelledby": "remove-title" },
    h("h2", { id: "remove-title" }, "Delete"),
    h("form", { class: "filters", role: "search", onsubmit: (e) => { e.preventDefault(); offset = 0; load(); } },
      h("label", { for: "admin-filter" }, "Name"), filter, h("button", { type: "submit" }, "Filter")),
    errorBox,
    h("table", { class: "admin-models" }, h("thead", {}, h("tr", {}, ["id", "name", "label", ""].map((t) => h("th", { scope: "col" }, t)))), table),
    h("nav", { class: "pager", "aria-label": "Pages" }, prev, range, next));
  load();
  return { element, reload: load };
}

export function showAdmin(main) {
  const removal = deleteList();
  fill(main, h("section", { class: "admin", "aria-labelledby": "admin-title" },
    h("h1", { id: "admin-title" }, "Admin"),
    tokenForm(() => {}),
    ingestForm(() => removal.reload()),
    removal.element));
}
