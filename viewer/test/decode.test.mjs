// node --test: the decoding of the page's embedded columns (lib/view/view.cpp writes them).
import { test } from "node:test";
import assert from "node:assert/strict";
import { base64ToBytes, decodeColumn, decodeData, row } from "../src/decode.js";

const b64 = (typed) => Buffer.from(typed.buffer, typed.byteOffset, typed.byteLength).toString("base64");

test("base64 of every length remainder", () => {
  for (const s of ["", "a", "ab", "abc", "abcd"]) {
    assert.deepEqual(Buffer.from(base64ToBytes(Buffer.from(s).toString("base64"))), Buffer.from(s));
  }
});

test("float32 columns come back bit for bit, row-major", () => {
  // values a float32 holds exactly and one it rounds: the page shows the file's float32 rounding
  const v = new Float32Array([0, -1.5, 2.5, 3.1415927, 1e-7, -20]);
  const c = decodeColumn({ t: "f32", w: 3, n: 2, b: b64(v) });
  assert.equal(c.length, 6);
  assert.equal(c.width, 3);
  assert.deepEqual(Array.from(c), Array.from(v));
  assert.deepEqual(row(c, 1), [v[3], v[4], v[5]]);
});

test("f64, i32 and u8 columns", () => {
  const f = new Float64Array([0.1, 1 / 3]);
  assert.deepEqual(Array.from(decodeColumn({ t: "f64", w: 1, n: 2, b: b64(f) })), [0.1, 1 / 3]);
  const i = new Int32Array([-1, 0, 2147483647]);
  assert.deepEqual(Array.from(decodeColumn({ t: "i32", w: 1, n: 3, b: b64(i) })), [-1, 0, 2147483647]);
  const u = new Uint8Array([0, 1, 1, 0, 255]);
  assert.deepEqual(Array.from(decodeColumn({ t: "u8", w: 1, n: 5, b: b64(u) })), [0, 1, 1, 0, 255]);
});

test("a column whose bytes do not match its shape is refused", () => {
  const v = new Float32Array([1, 2, 3]);
  assert.throws(() => decodeColumn({ t: "f32", w: 2, n: 2, b: b64(v) }, "position"), /position: 12 bytes, expected 16/);
  assert.throws(() => decodeColumn({ t: "f16", w: 1, n: 1, b: "" }), /unknown type f16/);
});

test("decodeData replaces every column in the tree and checks the format", () => {
  const pos = new Float32Array([1, 2, 3]);
  const text = JSON.stringify({ format: 1, files: [{ kind: "eval", trajectory: { position: { t: "f32", w: 3, n: 1, b: b64(pos) } }, name: "a.h5" }] });
  const d = decodeData(text);
  assert.ok(d.files[0].trajectory.position instanceof Float32Array);
  assert.deepEqual(row(d.files[0].trajectory.position, 0), [1, 2, 3]);
  assert.equal(d.files[0].name, "a.h5");
  assert.throws(() => decodeData(JSON.stringify({ format: 2 })), /unknown data format 2/);
});
