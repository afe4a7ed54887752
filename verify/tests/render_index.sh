#!/usr/bin/env bash
# Renders results/index.html in headless Chromium (Debian's `chromium`,
# installed here if missing; needs root and apt) and asserts the screenshot
# is not blank. Usage: bash verify/tests/render_index.sh [INDEX] [PNG]
# Measured on the 2-core machine: apt-get update + install chromium 146 s,
# the render 5 s — over the CI budget, so not in .ci/run (see README).
set -euo pipefail
cd "$(dirname "$0")/../.."
index="${1:-results/index.html}"
shot="${2:-$(mktemp -d)/index.png}"
if ! command -v chromium >/dev/null 2>&1; then
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -q chromium >/dev/null
fi
profile="$(mktemp -d)"
trap 'rm -rf "$profile"' EXIT
timeout 120 chromium --headless --no-sandbox --disable-gpu --disable-quic \
    --no-first-run --disable-background-networking --disable-component-update \
    --disable-sync --user-data-dir="$profile" --hide-scrollbars \
    --screenshot="$shot" --window-size=1280,2400 \
    "file://$(realpath "$index")" >/dev/null 2>&1
python3 - "$shot" <<'PY'
"""Decodes the 8-bit PNG (stdlib only) and asserts it is not blank."""
import struct, sys, zlib
data = open(sys.argv[1], "rb").read()
assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
pos, idat, w = 8, b"", None
while pos < len(data):
    n, kind = struct.unpack(">I4s", data[pos:pos + 8])
    body = data[pos + 8:pos + 8 + n]
    if kind == b"IHDR":
        w, h, depth, ctype = struct.unpack(">IIBB", body[:10])
        assert depth == 8, f"bit depth {depth}"
        bpp = {2: 3, 6: 4, 0: 1, 4: 2}[ctype]
    elif kind == b"IDAT":
        idat += body
    pos += 12 + n
raw = zlib.decompress(idat)
stride = w * bpp
prev = bytearray(stride)
grey = []
for y in range(h):
    f = raw[y * (stride + 1)]
    line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
    for i in range(stride):
        a = line[i - bpp] if i >= bpp else 0
        b = prev[i]
        c = prev[i - bpp] if i >= bpp else 0
        if f == 1: line[i] = (line[i] + a) & 255
        elif f == 2: line[i] = (line[i] + b) & 255
        elif f == 3: line[i] = (line[i] + (a + b) // 2) & 255
        elif f == 4:
            p = a + b - c
            pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
            line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
    prev = line
    if y % 4 == 0:
        grey.extend(line[x] for x in range(0, stride, bpp * 4))
mean = sum(grey) / len(grey)
var = sum((g - mean) ** 2 for g in grey) / len(grey)
dark = sum(1 for g in grey if g < 128) / len(grey)
print(f"{w}x{h} screenshot: mean {mean:.1f}, variance {var:.1f}, dark fraction {dark:.4f}")
# A blank (all-white or all-one-colour) page has variance ~0 and no dark pixels;
# the results page has text, tables and plots: variance in the hundreds.
assert var > 100 and dark > 0.01, "the rendered page looks blank"
PY
echo "rendered $index -> $shot"
