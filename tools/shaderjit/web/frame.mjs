// The viewer's frames (docs/viewer.md): parsing, placing exact pixels, and
// choosing the quality of drag previews. No DOM here: the page imports it,
// and so do the Node.js tests.

/// A frame: u32 header length N, the pixels, then N bytes of JSON header.
/// Data is an ArrayBuffer or a view of one (a Node.js Buffer).
export function parseFrame(data) {
  const bytes = data instanceof ArrayBuffer
    ? new Uint8Array(data)
    : new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
  const n = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength).getUint32(0, true);
  const header = JSON.parse(new TextDecoder().decode(bytes.subarray(bytes.length - n)));
  return {header, pixels: bytes.subarray(4, bytes.length - n)};
}

/// Places the pixels of an exact object frame ("rgb8-object" or
/// "rgb8-delta") into Data (RGBA, the whole image); Index holds the
/// object's pixel indices in scan order.
export function placeObjectPixels(data, index, header, pixels) {
  if (header.format === 'rgb8-object') {
    for (let i = 0, j = 0; i < index.length; i++, j += 3) {
      const o = index[i] << 2;
      data[o] = pixels[j];
      data[o + 1] = pixels[j + 1];
      data[o + 2] = pixels[j + 2];
    }
    return;
  }
  // A bit per object pixel, then the RGB of those whose bit is set.
  const maskBytes = (header.count + 7) >> 3;
  let j = maskBytes;
  for (let b = 0; b < maskBytes; b++) {
    let m = pixels[b];
    while (m) {
      const bit = 31 - Math.clz32(m & -m);
      m &= m - 1;
      const o = index[(b << 3) + bit] << 2;
      data[o] = pixels[j];
      data[o + 1] = pixels[j + 1];
      data[o + 2] = pixels[j + 2];
      j += 3;
    }
  }
}

/// How the next preview looks ({scale, quality}: 1/scale of the
/// resolution, JPEG quality), from what the last updates cost. A look's
/// cost is what it adds to an update: the server's encoding, the transfer
/// (its bytes over the link's throughput) and the page's decoding; the rest
/// of a round trip (request, shading, latency) does not depend on it. The
/// cost may take what is left of the period (40 ms: 25 updates/s) after
/// that rest, and at least MinCostMs. The look steps down a ladder, ordered
/// by size, while it costs more, and up while it costs well under and the
/// next step did not cost more when last tried (a step's cost is forgotten
/// after a while, so a faster link is found again). The floor, half the
/// resolution at quality 50, keeps edges readable.
export class PreviewQuality {
  constructor([minQuality, maxQuality], maxScale,
              {periodMs = 40, minCostMs = 10, forgetAfter = 40} = {}) {
    const q = (v) => Math.min(maxQuality, Math.max(minQuality, v));
    this.ladder = [];
    if (maxScale >= 2)
      for (const quality of [50, 70, 90])
        this.ladder.push({scale: 2, quality: q(quality)});
    for (const quality of [40, 60, 75, 90])
      this.ladder.push({scale: 1, quality: q(quality)});
    this.step = this.ladder.length - 1;
    this.periodMs = periodMs;
    this.minCostMs = minCostMs;
    this.forgetAfter = forgetAfter;
    this.costs = this.ladder.map(() => null);  // {ms, at}, per step
    this.updates = 0;
  }

  get level() { return this.ladder[this.step]; }

  /// Records a preview's timings: the round trip (fetchMs), the server's
  /// encoding (encodeMs), the transfer of the body (transferMs) and the
  /// decoding and drawing (drawMs). Returns the next look.
  record({fetchMs, encodeMs, transferMs, drawMs}) {
    const costMs = encodeMs + transferMs + drawMs;
    const budget = Math.max(this.minCostMs,
                            this.periodMs - (fetchMs - encodeMs - transferMs));
    const n = ++this.updates;
    this.costs[this.step] = {ms: costMs, at: n};
    const known = (k) => this.costs[k] && n - this.costs[k].at < this.forgetAfter
      ? this.costs[k].ms : null;
    if (costMs > budget) {
      this.step = Math.max(0, this.step - (costMs > 2 * budget ? 2 : 1));
    } else if (costMs < 0.6 * budget && this.step + 1 < this.ladder.length) {
      const next = known(this.step + 1);
      if (next === null || next <= budget)
        this.step++;
    }
    return this.level;
  }
}
