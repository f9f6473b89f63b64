# golden tests: scenes as regression cases (see run_golden.py)
