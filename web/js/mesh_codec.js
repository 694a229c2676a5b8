// Reading the display mesh the server sends (application/vnd.topomatch.mesh,
// "TMM1"; the layout is in docs/api.md and api/.../encoded_display_mesh.hpp).

/// {positions: Float32Array (3V, the model's coordinates), indices:
/// Uint16Array or Uint32Array (3T), sourceVertices, sourceFaces}. Throws on
/// bytes that are not a whole TMM1 mesh.
export function decodeMesh(buffer) {
  const view = new DataView(buffer);
  const magic = String.fromCharCode(...new Uint8Array(buffer, 0, Math.min(4, buffer.byteLength)));
  if (buffer.byteLength < 44 || magic !== "TMM1") throw new Error("not a topomatch display mesh");
  const v = view.getUint32(4, true);
  const t = view.getUint32(8, true);
  const low = [0, 1, 2].map((k) => view.getFloat32(20 + 4 * k, true));
  const size = [0, 1, 2].map((k) => view.getFloat32(32 + 4 * k, true));
  const wide = v > 65536;
  const indexStart = 44 + 6 * v + ((44 + 6 * v) % 4);
  if (buffer.byteLength !== indexStart + (wide ? 12 : 6) * t) throw new Error("truncated display mesh");
  const positions = new Float32Array(3 * v);
  for (let i = 0; i < 3 * v; ++i) {
    const k = i % 3;
    positions[i] = low[k] + (size[k] * view.getUint16(44 + 2 * i, true)) / 65535;
  }
  const indices = wide ? new Uint32Array(3 * t) : new Uint16Array(3 * t);
  for (let i = 0; i < 3 * t; ++i) {
    indices[i] = wide ? view.getUint32(indexStart + 4 * i, true) : view.getUint16(indexStart + 2 * i, true);
    if (indices[i] >= v) throw new Error("display mesh index out of range");
  }
  return { positions, indices, sourceVertices: view.getUint32(12, true), sourceFaces: view.getUint32(16, true) };
}
