# vm/abi: see DESIGN.md
