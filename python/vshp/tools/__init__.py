"""Studies and helpers of docs/model.md and docs/robustness.md: the grid unit's figures,
the wave and closure accuracy studies, the fuzz seeds, the program valgrind runs."""
