// Building the page's DOM. Every string that reaches the page becomes a text
// node: names and labels come from whoever uploaded a model, so nothing here
// parses HTML.

/// An element: `h("button", {class: "x", onclick: f}, "text", child)`.
/// Attributes starting with "on" become listeners, `dataset` an object of
/// data-* values; null, undefined and false attributes and children are skipped.
export function h(tag, attributes = {}, ...children) {
  const element = document.createElement(tag);
  for (const [name, value] of Object.entries(attributes ?? {})) {
    if (value === null || value === undefined || value === false) continue;
    if (name.startsWith("on")) element.addEventListener(name.slice(2), value);
    else if (name === "dataset") Object.assign(element.dataset, value);
    else if (name === "class") element.className = value;
    else element.setAttribute(name, value === true ? "" : String(value));
  }
  append(element, children);
  return element;
}

function append(element, children) {
  for (const child of children.flat(Infinity)) {
    if (child === null || child === undefined || child === false) continue;
    element.append(child instanceof Node ? child : document.createTextNode(String(child)));
  }
}

/// Replaces the children of `element`.
export function fill(element, ...children) {
  element.replaceChildren();
  append(element, children);
  return element;
}

/// A number with `digits` decimals, or "–" when it is not a number.
export function fixed(value, digits = 3) {
  return typeof value === "number" && Number.isFinite(value) ? value.toFixed(digits) : "–";
}

/// "12,345": counts in the page are read at a glance.
export function count(value) {
  return typeof value === "number" ? value.toLocaleString("en-US") : "–";
}
