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

/// The JPEG quality of the next preview, from what the last updates cost:
/// the bytes a frame may have are the measured throughput (bytes over the
/// time their transfer took) times what is left of the period after the
/// rest of a round trip (request, server, drawing). The quality steps down
/// while previews are over that and up while well under, within the
/// server's range (whose floor keeps edges readable).
export class PreviewQuality {
  constructor(min, max, {periodMs = 40, samples = 8} = {}) {
    this.min = min;
    this.max = max;
    this.quality = max;
    this.periodMs = periodMs;
    this.samples = samples;
    this.recent = [];  // {bytes, transferMs, otherMs}
  }

  /// Bytes/ms over the recent updates.
  throughput() {
    let bytes = 0, ms = 0;
    for (const s of this.recent) {
      bytes += s.bytes;
      ms += Math.max(s.transferMs, 0.25);
    }
    return ms > 0 ? bytes / ms : Infinity;
  }

  /// The bytes a preview may have.
  budget() {
    const other = this.recent.map((s) => s.otherMs).sort((a, b) => a - b);
    const otherMs = other.length ? other[other.length >> 1] : 0;
    return this.throughput() * Math.max(2, this.periodMs - otherMs);
  }

  /// Records an update: its bytes, the time their transfer took, the rest
  /// of its round trip, and whether it was a preview (only a preview's size
  /// says how its quality fares).
  record({bytes, transferMs, otherMs, preview}) {
    this.recent.push({bytes, transferMs, otherMs});
    if (this.recent.length > this.samples)
      this.recent.shift();
    if (!preview)
      return this.quality;
    const budget = this.budget();
    const step = bytes > 2 * budget ? 20 : 5;
    if (bytes > budget)
      this.quality = Math.max(this.min, this.quality - step);
    else if (bytes < 0.6 * budget)
      this.quality = Math.min(this.max, this.quality + 5);
    return this.quality;
  }
}
