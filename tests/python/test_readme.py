#!/usr/bin/python3
"""Every ```python block of README.md runs without an error (in a temporary folder, with the tpgr
module of this build). Run by ctest with PYTHONPATH = build/python."""

import os
import re
import subprocess
import sys
import tempfile
import unittest

README = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "README.md")


class Readme(unittest.TestCase):
    def test_python_blocks_run(self):
        with open(README) as f:
            blocks = re.findall(r"^```python\n(.*?)^```", f.read(), flags=re.S | re.M)
        self.assertGreaterEqual(len(blocks), 2)
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join(os.path.abspath(p) for p in env.get("PYTHONPATH", "").split(os.pathsep) if p)
        for k, code in enumerate(blocks):
            with self.subTest(block=k), tempfile.TemporaryDirectory() as tmp:
                r = subprocess.run([sys.executable, "-c", code], cwd=tmp, env=env, capture_output=True, text=True,
                                   timeout=600)
                self.assertEqual(r.returncode, 0, f"README block {k}:\n{code}\nstderr:\n{r.stderr}")


if __name__ == "__main__":
    unittest.main()
