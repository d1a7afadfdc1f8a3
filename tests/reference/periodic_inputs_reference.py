#!/usr/bin/python3
"""Reference values of the thesis's six periodic inputs (tpg-semantics.md section 9).

Writes tests/data/periodic_inputs_reference.json: for a set of decision indices i, the harness form
  2 sin(0.2 pi i), 2 cos(0.2 pi i), 2 sin(0.1 pi i), 2 cos(0.1 pi i), 2 sin(0.05 pi i), 2 cos(0.05 pi i)
and the text form
  sin(t), cos(t), sin(t)/2, cos(t)/2, sin(t)/3, cos(t)/3 with t = i,
each as Python evaluates the expression left to right (0.2 * pi * i is (0.2 * pi) * i).

sin/cos are math.sin/math.cos, i.e. the C library's. That is what the harness's np.sin computes
wherever numpy's float64 sin is glibc's (no AVX-512, or NPY_DISABLE_CPU_FEATURES set; see
classic_control_reference.py); numpy 1.24's SVML path on AVX-512 differs by 1 ulp on about two
thirds of these arguments, a difference no choice of ours could match across machines.
Run: /usr/bin/python3 tests/reference/periodic_inputs_reference.py
"""
import json
import math
import pathlib

INDICES = list(range(0, 100)) + list(range(100, 2001, 37)) + [1599, 1600, 1999, 2000]


def harness(i):
    out = []
    for f in (0.2, 0.1, 0.05):
        a = f * math.pi * i
        out += [2 * math.sin(a), 2 * math.cos(a)]
    return out


def text(i):
    t = float(i)
    s, c = math.sin(t), math.cos(t)
    return [s, c, s / 2, c / 2, s / 3, c / 3]


def main():
    doc = {
        "generator": "tests/reference/periodic_inputs_reference.py",
        "rows": [{"i": i, "harness": harness(i), "text": text(i)} for i in INDICES],
    }
    out = pathlib.Path(__file__).resolve().parents[1] / "data" / "periodic_inputs_reference.json"
    out.write_text(json.dumps(doc, indent=0) + "\n")
    print(f"wrote {out} ({len(INDICES)} indices)")


if __name__ == "__main__":
    main()
