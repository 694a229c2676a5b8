// The page topomatch serves at "/": a search by upload or by stored model, the
// explanation of a match in 3D, the collection's browser and the admin panel.
// One hash route per view (#/search, #/similar/ID, #/explain/RANK, #/browse,
// #/model/ID, #/admin), so that the back button and links behave.
import * as api from "./api.js";
import { fill } from "./dom.js";
import { errorText } from "./previews.js";
import { showSearch, showSimilar } from "./search.js";
import { showExplain } from "./explain.js";
import { showBrowse, showModel } from "./browse.js";
import { showAdmin } from "./admin.js";
import { sweep } from "./viewer.js";

const main = document.getElementById("main");
const titles = { search: "Search", similar: "More like this", explain: "Explain a match", browse: "Collection", model: "Model", admin: "Admin" };

const routes = [
  [/^#?\/?(search)?$/, () => showSearch(main)],
  [/^#\/similar\/(\d+)$/, (m, params) => showSimilar(main, Number(m[1]), params)],
  [/^#\/explain\/(\d+)$/, (m) => showExplain(main, Number(m[1]))],
  [/^#\/browse$/, (m, params) => showBrowse(main, params)],
  [/^#\/model\/(\d+)$/, (m) => showModel(main, Number(m[1]))],
  [/^#\/admin$/, () => showAdmin(main)],
];

function route() {
  const [path, queryText = ""] = location.hash.split("?");
  const params = new URLSearchParams(queryText);
  const section = path.split("/")[1] || "search";
  document.title = (titles[section] ?? "Search") + " · topomatch";
  for (const a of document.querySelectorAll("nav a")) {
    const current = a.dataset.section === section || (a.dataset.section === "search" && ["similar", "explain"].includes(section));
    if (current) a.setAttribute("aria-current", "page");
    else a.removeAttribute("aria-current");
  }
  fill(main);
  for (const [pattern, show] of routes) {
    const m = path.match(pattern);
    if (m) {
      show(m, params);
      sweep();
      // The focused link or button went with the old view (unless the new
      // one took the focus itself): start from its top, not from the page's end.
      if (document.activeElement === document.body) main.focus({ preventScroll: true });
      return;
    }
  }
  location.hash = "#/search";
}

// The skip link must not become a route.
document.querySelector(".skip").addEventListener("click", (e) => {
  e.preventDefault();
  main.focus();
});

/// The collection's size in the bar, refreshed after every route change and
/// whenever the admin view ingests or deletes a model.
async function status() {
  const element = document.getElementById("status");
  try {
    const health = await api.json("/healthz");
    element.textContent = health.models.toLocaleString("en-US") + " models";
  } catch (e) {
    element.textContent = errorText(e);
  }
}

window.addEventListener("hashchange", () => {
  route();
  status();
});
window.addEventListener("topomatch:collection-changed", status);
route();
status();
