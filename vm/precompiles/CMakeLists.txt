# vm/precompiles: see DESIGN.md
