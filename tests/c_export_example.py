#!/usr/bin/python3
"""README's "C export" block runs as written (in a temporary folder that links build/, configs/ and
examples/), and the exported Pendulum champion in examples/c_export/pendulum.c plays exactly the
episodes `tpg eval` plays: from the start state Gymnasium's reset(seed=S) draws (numpy's
Generator(PCG64(S)).uniform(-[pi, 1], [pi, 1])), the C program's return equals tpg eval's, bit for bit.
    tests/c_export_example.py BUILD_DIR SOURCE_DIR"""

import json
import os
import re
import subprocess
import sys
import tempfile
import unittest

import numpy as np

BUILD, SOURCE = (os.path.abspath(p) for p in sys.argv[1:3])


class CExportExample(unittest.TestCase):
    def test_readme_block_and_returns(self):
        with open(os.path.join(SOURCE, "README.md")) as f:
            section = f.read().split("## C export", 1)[1].split("\n## ", 1)[0]
        blocks = re.findall(r"^```sh\n(.*?)^```", section, flags=re.S | re.M)
        self.assertEqual(len(blocks), 1)
        with tempfile.TemporaryDirectory() as tmp:
            os.symlink(BUILD, os.path.join(tmp, "build"))
            for d in ("configs", "examples"):
                os.symlink(os.path.join(SOURCE, d), os.path.join(tmp, d))
            r = subprocess.run(["bash", "-euo", "pipefail", "-c", blocks[0]], cwd=tmp, capture_output=True, text=True,
                               timeout=600)
            self.assertEqual(r.returncode, 0, f"README block:\n{blocks[0]}\nstdout:\n{r.stdout}\nstderr:\n{r.stderr}")
            self.assertRegex(r.stdout, r"return -?[0-9.e+-]+\n$")
            champion = os.path.join(tmp, "runs", "pendulum", "champion.json")
            for seed in range(5):
                theta, thetadot = np.random.Generator(np.random.PCG64(seed)).uniform(low=[-np.pi, -1.0],
                                                                                   high=[np.pi, 1.0])
                out = subprocess.run([os.path.join(tmp, "runs", "pendulum", "pendulum"), repr(float(theta)), repr(float(thetadot))],
                                     capture_output=True, text=True, check=True).stdout
                got = float(out.split()[1])
                want = json.loads(subprocess.run([os.path.join(BUILD, "tpg"), "eval", champion, "--seed", str(seed),
                                                  "--episodes", "1", "--json"], capture_output=True, text=True,
                                                 check=True).stdout)["returns"][0]
                self.assertEqual(got.hex(), float(want).hex(), f"seed {seed}: C {got!r}, tpg eval {want!r}")


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1])
