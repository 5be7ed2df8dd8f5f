#!/usr/bin/env python3
"""Regenerates the measured sections of docs/fitting-real.md.

Fits the real recording (../shared/external/tfjs-asl-hand/asl_hand_3d.full.json)
with `handshape fit`, once with bone directions (the default for MediaPipe
input) and once with positions, against the built-in library, and rewrites
the blocks between `<!-- NAME begin -->` and `<!-- NAME end -->` in the doc.

    scripts/fitting_real_report.py [--cli build/release/apps/handshape/handshape]
"""
import argparse
import collections
import json
import os
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DOC = os.path.join(ROOT, "docs", "fitting-real.md")
DATA = os.path.join(ROOT, "..", "shared", "external", "tfjs-asl-hand", "asl_hand_3d.full.json")
# Frame ranges that show a letter, from the recording's README ("by eye").
# (the README's letter, the letter the video shows, first frame, last frame):
# frames 15-50 show K, not H (docs/fitting-real.md, with the frame and
# MediaPipe's own image landmarks).
LETTERS = [("H", "K", 15, 50), ("I", "I", 55, 80), ("D", "D", 130, 165)]


def fit(cli, residual):
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "fit.json")
        subprocess.run([cli, "fit", DATA, "--residual", residual, "--compact", "-o", out],
                       check=True, stderr=subprocess.DEVNULL)
        with open(out) as f:
            return json.load(f)


def nearest(frame):
    return frame["nearest"][0]["name"] if frame.get("nearest") else "-"


def counts(frames, a, b):
    c = collections.Counter(nearest(frames[i]) for i in range(a, b + 1))
    return ", ".join(f"{n} {k}" for n, k in c.most_common())


def percentile(values, q):
    s = sorted(values)
    if not s:
        return float("nan")
    k = q * (len(s) - 1)
    lo = int(k)
    hi = min(lo + 1, len(s) - 1)
    return s[lo] + (s[hi] - s[lo]) * (k - lo)


def summary(bones, positions):
    rows = []
    def row(label, fn, unit):
        rows.append(f"| {label} | {fn(bones)}{unit} | {fn(positions)}{unit} |")
    row("frames fitted", lambda d: f"{d['summary']['fitted']} of {d['summary']['frames']}", "")
    row("per-frame median residual, median over frames",
        lambda d: f"{d['summary']['median_of_frame_median_residual_mm']:.1f}", " mm")
    row("per-frame 95th-percentile residual, median over frames",
        lambda d: f"{d['summary']['median_of_frame_p95_residual_mm']:.1f}", " mm")
    row("per-frame 95th-percentile residual, 95th percentile over frames",
        lambda d: f"{d['summary']['p95_of_frame_p95_residual_mm']:.1f}", " mm")
    row("fitted hand length, median",
        lambda d: f"{statistics.median(f['hand_length_mm'] for f in d['frames']):.0f}", " mm")
    row("solver iterations per frame, mean",
        lambda d: f"{statistics.mean(f['report']['iterations'] for f in d['frames']):.1f}", "")
    return "\n".join(["| | bone directions (default) | positions (`--residual positions`) |",
                      "|---|---|---|"] + rows)


def letters(bones, positions):
    lines = ["| README | video | frames | bone directions: nearest (frames) | positions: nearest (frames) |",
             "|---|---|---|---|---|"]
    for readme, video, a, b in LETTERS:
        lines.append(f"| {readme} | {video} | {a}-{b} | {counts(bones['frames'], a, b)} | "
                     f"{counts(positions['frames'], a, b)} |")
    return "\n".join(lines)


def runs(d):
    # The CLI's segments: runs of frames with the same nearest shape.
    out = []
    for s in d["segments"]:
        span = f"{s['first']}" if s["first"] == s["last"] else f"{s['first']}-{s['last']}"
        out.append(f"{s['name']} {span}")
    return ", ".join(out)


def per_frame(d):
    lines = ["| frame | median | p95 | nearest | distance | start |", "|---|---|---|---|---|---|"]
    for f in d["frames"]:
        r = f["report"]
        n = f["nearest"][0] if f.get("nearest") else {"name": "-", "distance_mm": float("nan")}
        lines.append(f"| {f['frame']} | {r['residual_median_mm']:.1f} | {r['residual_p95_mm']:.1f} | "
                     f"{n['name']} | {n['distance_mm']:.1f} | {r['start'].replace('_', ' ')} |")
    return "\n".join(lines)


def replace_block(doc, name, text):
    begin, end = f"<!-- {name} begin -->", f"<!-- {name} end -->"
    a, b = doc.find(begin), doc.find(end)
    if a < 0 or b < a:
        sys.exit(f"{DOC} has no {begin} ... {end} block")
    return doc[: a + len(begin)] + "\n" + text + "\n" + doc[b:]


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--cli", default=os.path.join(ROOT, "build", "release", "apps", "handshape", "handshape"))
    args = p.parse_args()
    bones, positions = fit(args.cli, "bones"), fit(args.cli, "positions")
    with open(DOC) as f:
        doc = f.read()
    doc = replace_block(doc, "summary", summary(bones, positions))
    doc = replace_block(doc, "letters", letters(bones, positions))
    doc = replace_block(doc, "runs", runs(bones))
    doc = replace_block(doc, "per-frame", per_frame(bones))
    tmp = DOC + ".tmp"
    with open(tmp, "w") as f:
        f.write(doc)
    os.replace(tmp, DOC)
    print(letters(bones, positions))


if __name__ == "__main__":
    main()
