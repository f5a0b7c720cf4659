# Lint tests: rules of DESIGN.md that a tool enforces rather than review (STYLE.md, the Silkworm lesson).
swarm_test(NAME lint_test SOURCES float_lint.cpp float_lint_test.cpp TIMEOUT 60)
