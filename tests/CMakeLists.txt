# tests: unit/, golden/, fixtures/, bench/
