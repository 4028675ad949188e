// Decoding of the data `huauv view` embeds (lib/view/view.cpp): a JSON header whose numeric
// columns are {t: "f64" | "f32" | "i32" | "u8", w: width, n: rows, b: base64 of the
// little-endian values}. Binary, not decimal JSON: 4 bytes a float32 instead of ~10 characters.

const kTypes = { f64: Float64Array, f32: Float32Array, i32: Int32Array, u8: Uint8Array };

export function base64ToBytes(s) {
  const bin = atob(s);
  const out = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
  return out;
}

// One column as a typed array of n * w values (row-major). A column whose byte count does not
// match n * w * size throws: the page shows that error instead of wrong numbers.
export function decodeColumn(col, name = "column") {
  const T = kTypes[col.t];
  if (!T) throw new Error(`${name}: unknown type ${col.t}`);
  const bytes = base64ToBytes(col.b);
  const want = col.n * col.w * T.BYTES_PER_ELEMENT;
  if (bytes.length !== want) throw new Error(`${name}: ${bytes.length} bytes, expected ${want}`);
  // A fresh Uint8Array starts at offset 0 of its own buffer, so it is aligned for any type.
  const a = new T(bytes.buffer, 0, col.n * col.w);
  a.width = col.w;
  a.rows = col.n;
  return a;
}

// Every {t, w, n, b} object under `node` replaced by its typed array, in place.
export function decodeTree(node, path = "") {
  if (node === null || typeof node !== "object") return node;
  for (const k of Object.keys(node)) {
    const v = node[k];
    if (v && typeof v === "object" && typeof v.b === "string" && typeof v.t === "string") {
      node[k] = decodeColumn(v, path + k);
    } else if (v && typeof v === "object") {
      decodeTree(v, path + k + ".");
    }
  }
  return node;
}

// The page's data: the JSON text of <script id="huauv-data">, decoded.
export function decodeData(text) {
  const data = JSON.parse(text);
  if (data.format !== 1) throw new Error(`unknown data format ${data.format}`);
  return decodeTree(data);
}

// Row r of a width-w column as a plain array.
export function row(col, r) {
  const w = col.width || 1;
  return Array.from(col.subarray(r * w, r * w + w));
}
