// Pure functions on the arrays the server sends (src/view/view_data.h): reading the binary
// format, fitting a mesh into the view, shortest edge paths for feature picking, distortion.

// The "TMV1" format: magic, uint32 header length, JSON header, 4-byte aligned arrays.
export function parseBlob(buffer) {
  const bytes = new Uint8Array(buffer);
  const magic = String.fromCharCode(...bytes.subarray(0, 4));
  if (magic !== 'TMV1') throw new Error('not a topomap view blob');
  const length = new DataView(buffer).getUint32(4, true);
  const header = JSON.parse(new TextDecoder().decode(bytes.subarray(8, 8 + length)));
  const start = 8 + length;
  const out = { meta: header.meta };
  const types = { f32: Float32Array, u32: Uint32Array, u8: Uint8Array };
  for (const a of header.arrays) out[a.name] = new types[a.type](buffer, start + a.offset, a.count);
  return out;
}

// Centre and scale (to a bounding-box diagonal of 2) of xyz triples.
export function fitting(positions) {
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < positions.length; i += 3)
    for (let k = 0; k < 3; ++k) {
      const x = positions[i + k];
      if (x < lo[k]) lo[k] = x;
      if (x > hi[k]) hi[k] = x;
    }
  const centre = lo.map((l, k) => (l + hi[k]) / 2);
  const diagonal = Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) || 1;
  return { centre, scale: 2 / diagonal };
}

export function fitted(positions, fit) {
  const out = new Float32Array(positions.length);
  for (let i = 0; i < positions.length; i += 3)
    for (let k = 0; k < 3; ++k) out[i + k] = (positions[i + k] - fit.centre[k]) * fit.scale;
  return out;
}

// Vertex adjacency (compressed rows) of a triangle list.
export function adjacency(faces, vertices) {
  const count = new Uint32Array(vertices + 1);
  for (let f = 0; f < faces.length; f += 3)
    for (let k = 0; k < 3; ++k) {
      count[faces[f + k] + 1] += 1;
      count[faces[f + (k + 1) % 3] + 1] += 1;
    }
  for (let v = 0; v < vertices; ++v) count[v + 1] += count[v];
  const next = count.slice(0, vertices);
  const to = new Uint32Array(count[vertices]);
  for (let f = 0; f < faces.length; f += 3)
    for (let k = 0; k < 3; ++k) {
      const a = faces[f + k], b = faces[f + (k + 1) % 3];
      to[next[a]++] = b;
      to[next[b]++] = a;
    }
  return { start: count, to };
}

// The shortest edge path from a to b (Dijkstra on edge lengths), vertices a ... b.
export function shortestPath(adj, positions, a, b) {
  const n = adj.start.length - 1;
  const dist = new Float64Array(n).fill(Infinity), from = new Int32Array(n).fill(-1);
  const heap = [];  // [distance, vertex], a binary heap
  const push = (d, v) => {
    heap.push([d, v]);
    for (let i = heap.length - 1; i > 0;) {
      const p = (i - 1) >> 1;
      if (heap[p][0] <= heap[i][0]) break;
      [heap[p], heap[i]] = [heap[i], heap[p]];
      i = p;
    }
  };
  const pop = () => {
    const top = heap[0], last = heap.pop();
    if (heap.length) {
      heap[0] = last;
      for (let i = 0;;) {
        const l = 2 * i + 1, r = l + 1;
        let m = i;
        if (l < heap.length && heap[l][0] < heap[m][0]) m = l;
        if (r < heap.length && heap[r][0] < heap[m][0]) m = r;
        if (m === i) break;
        [heap[m], heap[i]] = [heap[i], heap[m]];
        i = m;
      }
    }
    return top;
  };
  dist[a] = 0;
  push(0, a);
  while (heap.length) {
    const [d, v] = pop();
    if (d > dist[v]) continue;
    if (v === b) break;
    for (let e = adj.start[v]; e < adj.start[v + 1]; ++e) {
      const w = adj.to[e];
      const nd = d + Math.hypot(positions[3 * v] - positions[3 * w], positions[3 * v + 1] - positions[3 * w + 1], positions[3 * v + 2] - positions[3 * w + 2]);
      if (nd < dist[w]) {
        dist[w] = nd;
        from[w] = v;
        push(nd, w);
      }
    }
  }
  if (!isFinite(dist[b])) return null;
  const path = [b];
  while (path[path.length - 1] !== a) path.push(from[path[path.length - 1]]);
  return path.reverse();
}

function triangleArea(p, a, b, c) {
  const ux = p[3 * b] - p[3 * a], uy = p[3 * b + 1] - p[3 * a + 1], uz = p[3 * b + 2] - p[3 * a + 2];
  const vx = p[3 * c] - p[3 * a], vy = p[3 * c + 1] - p[3 * a + 1], vz = p[3 * c + 2] - p[3 * a + 2];
  return 0.5 * Math.hypot(uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx);
}

// Per face, the symmetric Dirichlet energy (|J|^2 + |J^-1|^2) / 4 of the affine map from the
// source triangle to the target triangle, both surfaces scaled to unit area (1 for an isometry).
export function faceDistortion(source, target, faces) {
  const F = faces.length / 3;
  let as = 0, at = 0;
  for (let f = 0; f < F; ++f) {
    as += triangleArea(source, faces[3 * f], faces[3 * f + 1], faces[3 * f + 2]);
    at += triangleArea(target, faces[3 * f], faces[3 * f + 1], faces[3 * f + 2]);
  }
  const ss = 1 / Math.sqrt(as || 1), st = 1 / Math.sqrt(at || 1);
  const out = new Float32Array(F);
  const e = (p, s, i, j) => [(p[3 * j] - p[3 * i]) * s, (p[3 * j + 1] - p[3 * i + 1]) * s, (p[3 * j + 2] - p[3 * i + 2]) * s];
  const dot = (u, v) => u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
  for (let f = 0; f < F; ++f) {
    const v = [faces[3 * f], faces[3 * f + 1], faces[3 * f + 2]];
    const A = triangleArea(source, v[0], v[1], v[2]) * ss * ss, B = triangleArea(target, v[0], v[1], v[2]) * st * st;
    if (!(A > 0) || !(B > 0)) {
      out[f] = Infinity;
      continue;
    }
    // |J|_F^2 = sum over corners of cot(source angle) * |opposite target edge|^2 / (2 A)
    let frob = 0;
    for (let k = 0; k < 3; ++k) {
      const i = v[k], j = v[(k + 1) % 3], o = v[(k + 2) % 3];
      const u = e(source, ss, o, i), w = e(source, ss, o, j);
      const cot = dot(u, w) / (2 * A);
      const t = e(target, st, i, j);
      frob += cot * dot(t, t);
    }
    frob /= 2 * A;
    const det = B / A;
    out[f] = (frob * (1 + 1 / (det * det))) / 4;
  }
  return out;
}

// Per vertex, the mean of its faces' values (finite ones).
export function vertexMean(values, faces, vertices) {
  const sum = new Float32Array(vertices), n = new Uint32Array(vertices);
  for (let f = 0; f < values.length; ++f) {
    if (!isFinite(values[f])) continue;
    for (let k = 0; k < 3; ++k) {
      sum[faces[3 * f + k]] += values[f];
      n[faces[3 * f + k]] += 1;
    }
  }
  for (let v = 0; v < vertices; ++v) sum[v] = n[v] ? sum[v] / n[v] : 1;
  return sum;
}

// A heat colour for a distortion value: white at 1, through yellow to red at 10 and beyond (log scale).
export function heat(value) {
  const t = Math.min(1, Math.max(0, Math.log10(Math.max(value, 1))));
  return t < 0.5 ? [1, 1, 1 - 2 * t] : [1, 1 - 2 * (t - 0.5), 0];
}
