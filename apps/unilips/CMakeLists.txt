# The CLI: thin; CLI11 stays in main.cpp only (heavy to compile).
