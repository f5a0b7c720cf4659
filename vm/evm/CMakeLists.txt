# vm/evm: see DESIGN.md
