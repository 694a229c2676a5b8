// The page's only way to the server: the public JSON API of docs/api.md.
// Every failure becomes an ApiError carrying the API's own code and message,
// which the page shows as they are.

export const base = "/api/v1";

export class ApiError extends Error {
  constructor(status, code, message) {
    super(message);
    this.status = status;
    this.code = code;
  }
}

async function failure(response) {
  const text = await response.text();
  try {
    const body = JSON.parse(text);
    if (body?.error?.code) return new ApiError(response.status, body.error.code, body.error.message ?? "");
  } catch {
    // not JSON: a proxy's page, say; shown below as it came
  }
  return new ApiError(response.status, "http_" + response.status, text.trim() || response.statusText);
}

async function request(path, options = {}) {
  let response;
  try {
    response = await fetch(base + path, options);
  } catch (e) {
    throw new ApiError(0, "network_error", "the server did not answer (" + e.message + ")");
  }
  if (!response.ok) throw await failure(response);
  return response;
}

export async function json(path, options) {
  return (await request(path, options)).json();
}

/// Query string of the defined entries of `params`.
export function query(params) {
  const q = new URLSearchParams();
  for (const [k, v] of Object.entries(params)) if (v !== undefined && v !== null && v !== "") q.set(k, String(v));
  const text = q.toString();
  return text ? "?" + text : "";
}

function form(file) {
  const body = new FormData();
  body.append("mesh", file, file.name);
  return body;
}

/// Whether a method has point pairs to explain (docs/api.md, POST /search).
export const explains = (method) => method === "spectral" || method === "paper";

/// POST /search with the file; `onProgress(fraction)` while it uploads.
export const search = (file, { k, method }, onProgress = () => {}) =>
  upload("/search" + query({ k, method, explain: explains(method) ? 1 : undefined }), file, {}, onProgress).then((r) => r.body);

export const similar = (id, { k, method }) =>
  json(`/models/${id}/similar` + query({ k, method, explain: explains(method) ? 1 : undefined }));

export const model = (id) => json(`/models/${id}`);
export const models = (params) => json("/models" + query(params));
export const labels = () => json("/labels");

/// The display mesh (application/vnd.topomatch.mesh) of a stored model.
export async function storedMesh(id, maxVertices) {
  return (await request(`/models/${id}/mesh` + query({ max_vertices: maxVertices }))).arrayBuffer();
}

/// The display mesh of a file that is not stored (the query of a search).
export async function uploadedMesh(file, maxVertices) {
  const response = await request("/mesh" + query({ max_vertices: maxVertices }), { method: "POST", body: form(file) });
  return response.arrayBuffer();
}

/// No header at all without a token, so that the API answers with what is
/// missing rather than with what is malformed.
function bearer(token) {
  return token ? { Authorization: "Bearer " + token } : {};
}

/// POST of `file` as multipart with upload progress (fetch reports none):
/// resolves with {status, body (the JSON answer)}, rejects with an ApiError.
function upload(path, file, headers, onProgress) {
  return new Promise((resolve, reject) => {
    const xhr = new XMLHttpRequest();
    xhr.open("POST", base + path);
    for (const [name, value] of Object.entries(headers)) xhr.setRequestHeader(name, value);
    xhr.upload.onprogress = (e) => e.lengthComputable && onProgress(e.loaded / e.total);
    xhr.onerror = () => reject(new ApiError(0, "network_error", "the server did not answer"));
    xhr.onload = () => {
      let body = null;
      try {
        body = JSON.parse(xhr.responseText);
      } catch {
        body = null;
      }
      if (xhr.status >= 200 && xhr.status < 300) resolve({ status: xhr.status, body });
      else if (body?.error?.code) reject(new ApiError(xhr.status, body.error.code, body.error.message ?? ""));
      else reject(new ApiError(xhr.status, "http_" + xhr.status, xhr.responseText.trim() || xhr.statusText));
    };
    xhr.send(form(file));
  });
}

/// POST /admin/models: resolves with {status (201 new, 200 already stored), body}.
export const ingest = (file, { token, label, name }, onProgress) =>
  upload("/admin/models" + query({ name: name || file.name, label }), file, bearer(token), onProgress);

export const remove = (id, token) => json(`/admin/models/${id}`, { method: "DELETE", headers: bearer(token) });
