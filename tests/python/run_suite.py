"""Runs one unittest module as a ctest case. Exits 77, which ctest reports as Skipped, when every
test of the module skipped itself (a build without the plugin or tool it needs), so a suite that
checked nothing does not read as Passed; a partly skipped suite passes and lists its skips."""

import os
import sys
import unittest

SKIPPED = 77


def main(module):
    # like `python -m unittest`: modules are found in the working folder
    sys.path.insert(0, os.getcwd())
    suite = unittest.defaultTestLoader.loadTestsFromName(module)
    result = unittest.TextTestRunner(verbosity=2).run(suite)
    if not result.wasSuccessful():
        return 1
    if result.testsRun and len(result.skipped) == result.testsRun:
        reasons = sorted({reason for _, reason in result.skipped})
        print(f"SKIPPED: every test of {module} skipped itself: {'; '.join(reasons)}")
        return SKIPPED
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
