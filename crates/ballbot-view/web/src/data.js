// The recording embedded in the page (crates/ballbot-view/src/page.rs writes it): columns as
// base64 of little-endian floats, decoded into typed arrays; values between rows interpolated.

function bytes(b64) {
  const text = atob(b64);
  const out = new Uint8Array(text.length);
  for (let k = 0; k < text.length; k++) out[k] = text.charCodeAt(k);
  return out;
}

export function decodeF32(b64) {
  return new Float32Array(bytes(b64).buffer);
}

export function decodeF64(b64) {
  return new Float64Array(bytes(b64).buffer);
}

// The data as the page uses it: time, columns by name, and what the recorder measured.
export function readData(json) {
  if (json.format !== 1) throw new Error(`unknown data format ${json.format}`);
  const time = decodeF64(json.time);
  const columns = {};
  for (const [name, b64] of Object.entries(json.columns)) {
    columns[name] = decodeF32(b64);
    if (columns[name].length !== time.length) {
      throw new Error(`column ${name} has ${columns[name].length} rows, time ${time.length}`);
    }
  }
  return {
    ...json,
    time,
    columns,
    n: time.length,
    t0: time[0],
    t1: time[time.length - 1],
    has: (name) => name in columns,
  };
}

// Where t is among the rows: index i and fraction f, the value being a[i] + f (a[i+1] - a[i]).
// Outside the recording the first or last row.
export function locate(time, t) {
  const n = time.length;
  if (!(t > time[0])) return { i: 0, f: 0 };
  if (t >= time[n - 1]) return { i: n - 1, f: 0 };
  let lo = 0;
  let hi = n - 1;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (time[mid] <= t) lo = mid;
    else hi = mid;
  }
  const span = time[hi] - time[lo];
  return { i: lo, f: span > 0 ? (t - time[lo]) / span : 0 };
}

export function valueAt(column, at) {
  const a = column[at.i];
  return at.f === 0 ? a : a + at.f * (column[at.i + 1] - a);
}
